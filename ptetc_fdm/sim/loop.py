"""The closed loop: measure -> control -> trigger -> hold -> plant.step -> record.

One call per step for the whole team. The loop knows the plant only through
:class:`ptetc_fdm.plants.base.Plant` and the controller only through
``compute(k, t, obs, held_thrust, held_surf) -> (thrust, surfaces)`` plus its
``signals`` (N, S) and ``margins`` (N, 4) arrays and ``thresholds``.

Step k at time t_k = grid[k]:

1. measure: obs_k (the plant's observation, (N, 15)); non-finite values stop the run;
2. band monitor: the true states (V, roll, pitch, yaw) against their bands; leaving a
   band stops the run (``stop_on_band_exit``) or is counted;
3. control: commands from the law; a consensus error leaving its transform domain
   (eq. 11) or a non-finite command stops the run;
4. trigger: each channel's rule decides which UAVs send (the first step always sends);
5. hold: the actuators keep the last value sent;
6. record: one row (recorder.record), then the optional on_step callback;
7. plant.step with the held values and the step's disturbances.

With sensors (``sensors``) the law (3) sees their measurement of obs_k while the band
monitor (2) and the record keep the true obs_k; with command links (``actuator_links``)
the triggers compare with the last value sent and the plant (7) gets the last value
delivered; with a broadcast network (``broadcast``) the law's neighbour terms use the
last packets delivered (docs/realism.md).

A stop raises :class:`ptetc_fdm.errors.SimulationStopped` with one line naming the
UAV, the variable, the time and the value; the exception carries ``result`` (a
:class:`RunResult` of everything up to the stop, the recorder included) and
``uav`` (1-based), ``variable``, ``time``, ``value``, ``step``.

Three implementations of the same loop. When the controller offers a compiled
per-step kernel (``kernel_data``, as :class:`ptetc_fdm.control.ptetc.PTETCController`
does) and the recorder is an :class:`ArrayRecorder`, steps 1-6 run in one compiled
call (:func:`step_core`) and only ``plant.step`` (and the stop messages) stay in
Python: the plant stays behind its interface, whatever it is. A
:class:`ptetc_fdm.control.interface.Controller` behind a
:class:`ptetc_fdm.sim.userlaw.LawRunner` (a user's law, the baseline) runs between
:func:`measure_core` and :func:`command_core` (:func:`_run_split`), or inside
:func:`kernel_core` when it offers a kernel. Otherwise (the command-filtered law, another
recorder) the loop below calls ``controller.compute`` and ``recorder.record`` step by
step. All give the same rows, stops and messages.
"""

from __future__ import annotations

from typing import Callable, NamedTuple, Optional

import numpy as np

from ptetc_fdm.control.law_types import BAND_VARIABLES, N_SIGNALS, SIGNAL_NAMES, StateBands
from ptetc_fdm.control.ptetc import kernel_step, thresholds_from_triggers
from ptetc_fdm.control.triggers import TriggerSpec, fires, hold
from ptetc_fdm.errors import SimulationStopped
from ptetc_fdm.jit import kernel
from ptetc_fdm.plants.base import OBS_NAMES
from ptetc_fdm.sim.userlaw import LawRunner

#: Observation columns of the banded variables (V, roll, pitch, yaw).
BAND_OBS_COLUMNS = (12, 6, 7, 8)
_DISPLAY = (("V", "m/s", 1.0), ("roll", "deg", 180.0 / np.pi), ("pitch", "deg", 180.0 / np.pi),
            ("yaw", "deg", 180.0 / np.pi))


class Disturbances(NamedTuple):
    """d_v (K, N, 3) in m/s^2 and d_w (K, N, 3) in rad/s^2 on the grid (eq. 1)."""

    d_v: np.ndarray
    d_w: np.ndarray


class BandMonitor:
    """Checks the true states against their bands at every step.

    ``violations`` (N, 4) counts the steps outside, ``worst`` (N, 4) is the smallest
    margin min(x - lo, hi - x) seen (negative: violated), ``worst_step`` where.
    Columns: V, roll, pitch, yaw.
    """

    def __init__(self, bands: StateBands, k0: int = 0):
        self.bands, self.k0 = bands, k0         # the bands of steps k0, k0 + 1, ...
        n = bands.lo.shape[1]
        # Two buffers (what the compiled loop takes): (worst, margin) and (violations, worst_step).
        self._f = np.zeros((n, 4, 2))
        self._i = np.zeros((n, 4, 2), dtype=np.int64)
        self.worst, self.margin = self._f[:, :, 0], self._f[:, :, 1]
        self.violations, self.worst_step = self._i[:, :, 0], self._i[:, :, 1]
        self.worst[:] = np.inf
        self.worst_step[:] = -1
        self.steps = 0

    def check(self, k: int, obs) -> np.ndarray:
        """Margins (N, 4) of obs against the bands of step k; updates the statistics."""
        lo, hi = self.bands.lo[k - self.k0], self.bands.hi[k - self.k0]
        for j, col in enumerate(BAND_OBS_COLUMNS):
            x = obs[:, col]
            self.margin[:, j] = np.minimum(x - lo[:, j], hi[:, j] - x)
        m = self.margin
        self.violations += ~(m > 0.0)
        better = m < self.worst
        self.worst[better] = m[better]
        self.worst_step[better] = k
        self.steps += 1
        return m

    def summary(self) -> dict:
        """{'UAV i': {var: {'violations': n, 'worst_margin': m (SI)}}}."""
        out = {}
        for i in range(self.violations.shape[0]):
            out[f"UAV {i + 1}"] = {
                BAND_VARIABLES[j]: {"violations": int(self.violations[i, j]),
                                    "worst_margin": float(self.worst[i, j]),
                                    "worst_step": int(self.worst_step[i, j])}
                for j in range(4)}
        return out


class ArrayRecorder:
    """Preallocated arrays, one row per step (K rows at most).

    Arrays: t (K,), obs (K, N, 15), thrust_cmd (K, N) N, surf_cmd (K, N, 3) rad,
    thrust_held, surf_held (the values applied over the step), fired_thrust,
    fired_surf (K, N) bool, signals (K, N, S) (``SIGNAL_NAMES``), domain_margin
    (K, N, 4) (consensus errors to their transform domain), state_margin (K, N, 4)
    (states to their bands; V in m/s, angles in rad), band_lo, band_hi (K, N, 4) (the
    bands of the step, the same units).

    ``n`` steps are recorded in all; row r holds step ``start + r`` and ``rows`` =
    n - start rows are filled. Without ``on_full`` the recorder holds a whole run
    (start stays 0). With it, it holds one block of K steps of a longer run: before a
    step that finds the block full, ``on_full(recorder)`` takes the rows and the
    block starts again at that step (memory does not grow with the run).
    """

    def __init__(self, n_steps: int, n_uav: int, n_signals: int = N_SIGNALS, on_full=None,
                 applied: bool = False):
        self.n = 0
        self.start = 0
        self.on_full = on_full
        self.t = np.full(n_steps, np.nan)
        # One float buffer (K, N, W) and one bool buffer (K, N, 2) with the arrays as views
        # (what the compiled loop writes; the layout is _recorder_columns).
        self._f = np.full((n_steps, n_uav, _recorder_columns(n_signals)[-1]), np.nan)
        self._b = np.zeros((n_steps, n_uav, 2), dtype=bool)
        #: With actuators: the plant's actuator positions at each step's time (K, N, 4), else None.
        self.applied = np.full((n_steps, n_uav, 4), np.nan) if applied else None
        #: Arrays of the effects that are on (sensors, network), (K, N, ...) each: written
        #: by the loop in Python, logged in columns of their own (:meth:`add_extra`).
        self.extra = {}
        self._views()

    def _views(self) -> None:
        cols = _recorder_columns(self._f.shape[2] - _recorder_columns(0)[-1])
        f = self._f
        self.obs = f[:, :, cols[0]:cols[1]]
        self.thrust_cmd = f[:, :, cols[1]]
        self.surf_cmd = f[:, :, cols[2]:cols[3]]
        self.thrust_held = f[:, :, cols[3]]
        self.surf_held = f[:, :, cols[4]:cols[5]]
        self.signals = f[:, :, cols[5]:cols[6]]
        self.domain_margin = f[:, :, cols[6]:cols[7]]
        self.state_margin = f[:, :, cols[7]:cols[8]]
        self.band_lo = f[:, :, cols[8]:cols[9]]
        self.band_hi = f[:, :, cols[9]:cols[10]]
        self.fired_thrust = self._b[:, :, 0]
        self.fired_surf = self._b[:, :, 1]

    def add_extra(self, name: str, width: int, dtype=float) -> np.ndarray:
        """An extra array (K, N, width) named ``name`` (NaN or 0 until written)."""
        k, n = self._f.shape[:2]
        self.extra[name] = np.full((k, n, width), np.nan) if dtype is float else np.zeros((k, n, width), dtype)
        return self.extra[name]

    def buffers(self) -> dict:
        """Every array it holds by name, K rows each (what :meth:`over` takes)."""
        out = {"t": self.t, "f": self._f, "b": self._b, **{f"extra.{k}": a for k, a in self.extra.items()}}
        if self.applied is not None:
            out["applied"] = self.applied
        return out

    @classmethod
    def over(cls, buffers: dict, start: int, n: int) -> "ArrayRecorder":
        """A recorder whose arrays are ``buffers`` (named as :meth:`buffers` names them,
        not copied), its rows steps start, start + 1, ..., n - 1."""
        rec = cls.__new__(cls)
        rec.n, rec.start, rec.on_full = n, start, None
        rec.t, rec._f, rec._b, rec.applied = buffers["t"], buffers["f"], buffers["b"], buffers.get("applied")
        rec.extra = {k[len("extra."):]: a for k, a in buffers.items() if k.startswith("extra.")}
        rec._views()
        return rec

    @property
    def rows(self) -> int:
        """Filled rows (steps start..n-1)."""
        return self.n - self.start

    def row(self, k: int) -> int:
        """The row of step k, after handing a full block to ``on_full``."""
        if k - self.start >= self.t.shape[0] and self.on_full is not None:
            self.on_full(self)
            self.start = self.n
        return k - self.start

    def record(self, k, t, obs, thrust_cmd, surf_cmd, thrust_held, surf_held,
               fired_thrust, fired_surf, signals, domain_margin, state_margin, band_lo, band_hi):
        r = self.row(k)
        self.t[r] = t
        self.obs[r] = obs
        self.thrust_cmd[r] = thrust_cmd
        self.surf_cmd[r] = surf_cmd
        self.thrust_held[r] = thrust_held
        self.surf_held[r] = surf_held
        self.fired_thrust[r] = fired_thrust
        self.fired_surf[r] = fired_surf
        self.signals[r] = signals
        self.domain_margin[r] = domain_margin
        self.state_margin[r] = state_margin
        self.band_lo[r] = band_lo
        self.band_hi[r] = band_hi
        self.n = k + 1

    def signal(self, name: str) -> np.ndarray:
        """One logged signal over the filled rows, (rows, N)."""
        return self.signals[:self.rows, :, SIGNAL_NAMES.index(name)]

    def events(self, channel: str):
        """Events of 'thrust' or 'surfaces' in the filled rows: (t (E,), uav (E,) 0-based,
        value (E,) or (E, 3))."""
        if channel == "thrust":
            fired, value = self.fired_thrust[:self.rows], self.thrust_held[:self.rows]
        elif channel == "surfaces":
            fired, value = self.fired_surf[:self.rows], self.surf_held[:self.rows]
        else:
            raise ValueError(f"channel must be 'thrust' or 'surfaces', got {channel!r}")
        k, i = np.nonzero(fired)
        return self.t[k], i, value[k, i]


def _recorder_columns(n_signals: int) -> tuple:
    """Column starts in ArrayRecorder's float buffer: obs, thrust_cmd, surf_cmd,
    thrust_held, surf_held, signals, domain_margin, state_margin, band_lo, band_hi, and
    the width."""
    n_obs = len(OBS_NAMES)
    return (0, n_obs, n_obs + 1, n_obs + 4, n_obs + 5, n_obs + 8, n_obs + 8 + n_signals,
            n_obs + 12 + n_signals, n_obs + 16 + n_signals, n_obs + 20 + n_signals,
            n_obs + 24 + n_signals)


class RunResult(NamedTuple):
    """What a run leaves: steps done, the last observation (after the last step),
    the band monitor, the recorder, and the stop message (None if it ran to the end)."""

    steps: int
    final_obs: np.ndarray
    monitor: BandMonitor
    recorder: object
    stopped: Optional[str]


def trigger_statistics(fired: np.ndarray, t: np.ndarray) -> dict:
    """Events per UAV and inter-event times of a fired array (K, N) on times t (K,).

    Returns {'events': (N,), 'min_gap': (N,), 'median_gap': (N,), 'one_step_share': (N,)}
    (gaps in s; one_step_share is the fraction of gaps of a single grid step; NaN with
    fewer than two events).
    """
    n = fired.shape[1]
    events = fired.sum(axis=0)
    min_gap = np.full(n, np.nan)
    med_gap = np.full(n, np.nan)
    one = np.full(n, np.nan)
    step = t[1] - t[0] if t.shape[0] > 1 else np.nan
    for i in range(n):
        ti = t[fired[:, i]]
        if ti.size > 1:
            gaps = np.diff(ti)
            min_gap[i] = gaps.min()
            med_gap[i] = np.median(gaps)
            one[i] = np.mean(gaps < 1.5 * step)
    return {"events": events, "min_gap": min_gap, "median_gap": med_gap, "one_step_share": one}


def _stop(message, uav, variable, t, value, k, result):
    exc = SimulationStopped(message)
    exc.uav, exc.variable, exc.time, exc.value, exc.step = uav, variable, t, value, k
    exc.result = result
    return exc


def _first_bad(mask):
    """(i, j) of the first True in a 2-D mask."""
    idx = np.argwhere(mask)[0]
    return int(idx[0]), int(idx[1])


# The stops, one function per kind: (message, uav 1-based, variable, value).
def _obs_stop(i, j, obs, k, t):
    msg = (f"UAV {i + 1}: {OBS_NAMES[j]} = {obs[i, j]} is not finite at t = {t:.3f} s "
           f"(step {k})")
    return msg, i + 1, OBS_NAMES[j], float(obs[i, j])


def _band_stop(i, j, obs, bands, b, k, t):
    return (_band_message(i, j, obs, bands, b, k, t), i + 1, BAND_VARIABLES[j],
            float(obs[i, BAND_OBS_COLUMNS[j]]))


def _domain_stop(i, j, signals, k, t):
    e = signals[i, (0, 7, 8, 9)[j]]
    scale = _DISPLAY[j][2]
    msg = (f"UAV {i + 1}: consensus error of {BAND_VARIABLES[j]} = {e * scale:.6g} "
           f"{_DISPLAY[j][1]} left its transform domain (eq. 11) at t = {t:.3f} s "
           f"(step {k})")
    return msg, i + 1, f"e_{BAND_VARIABLES[j]}", float(e)


def _command_stop(i, j, cmd_t, cmd_d, k, t):
    """j < 0: the thrust command of UAV i; else surface j."""
    if j < 0:
        var, val = "Tx command", float(cmd_t[i])
    else:
        var, val = ("aileron", "elevator", "rudder")[j] + " command", float(cmd_d[i, j])
    return f"UAV {i + 1}: {var} = {val} is not finite at t = {t:.3f} s (step {k})", i + 1, var, val


def run_closed_loop(plant, controller, thrust_trigger: TriggerSpec, surface_trigger: TriggerSpec,
                    grid: np.ndarray, x0: np.ndarray, disturbances: Optional[Disturbances],
                    state_bands: Optional[StateBands], recorder=None,
                    on_step: Optional[Callable] = None, stop_on_band_exit: bool = True,
                    thrust0=None, surf0=None, inputs: Optional[Callable] = None,
                    sensors=None, actuator_links=None, broadcast=None) -> RunResult:
    """Fly the team over the time grid (K,) with step plant.dt.

    Parameters
    ----------
    plant : Plant
        Reset here with x0 (N, 12) and the initial held inputs thrust0 (N,) N and
        surf0 (N, 3) rad (default zeros; the first step always sends a command).
    controller : object with compute(k, t, obs, held_thrust, held_surf), signals,
        margins, thresholds (e.g. :class:`ptetc_fdm.control.ptetc.PTETCController`,
        whose references and error bands are sampled on the same grid).
    thrust_trigger, surface_trigger : TriggerSpec
        The rules of the two channels; the controller's thresholds must match them.
    grid : ndarray (K,)
        Control instants; grid[k+1] - grid[k] must equal plant.dt.
    disturbances : Disturbances
        d_v, d_w on the grid, held over each step.
    state_bands : StateBands
        The true-state constraints on the grid (for the monitor and the stop).
    inputs : callable(k0, k1) -> (Disturbances, StateBands, ReferenceSamples), optional
        Instead of disturbances and state_bands (then None): those of steps k0..k1-1
        and the references, asked for block by block, so that no array spans the whole
        grid. A controller with ``load_block`` that holds fewer steps than the run
        (``block_steps``) is handed each block's state bands and references
        (:meth:`PTETCController.load_block`; None: its own); blocks are of its size,
        else of BLOCK_STEPS.
    recorder : object with record(...) like :class:`ArrayRecorder` (default: a new one).
    on_step : callable(k, t, obs, thrust_held, surf_held, fired_thrust, fired_surf), optional.
    stop_on_band_exit : bool
        Stop when a true state leaves its band (otherwise count it and go on; a
        consensus error leaving its transform domain always stops).
    sensors : ptetc_fdm.world.sensors.SensorModel, optional
        The law sees its measurement of the observation (the band monitor and the
        recorder's obs the true one; the recorder's extra ``meas`` the measured).
    actuator_links : ptetc_fdm.world.network.ActuatorNetwork, optional
        The triggers' packets reach the actuators through it: the plant gets the last
        value delivered (the recorder's held columns), the law and the triggers keep the
        last value sent (extras ``sent``, ``net_status``, ``net_deliver``).
    broadcast : ptetc_fdm.world.network.BroadcastNetwork, optional
        The neighbour packets through links: the controller must have one attached
        (``attach_broadcast``), whose arrivals are filled block by block here.

    Returns
    -------
    RunResult

    Raises
    ------
    SimulationStopped
        One line naming UAV, variable, time and value; ``.result`` holds the run so far.
    """
    grid = np.asarray(grid, dtype=float)
    n_steps = grid.shape[0]
    n = plant.n_uav
    if n_steps > 1 and not np.allclose(np.diff(grid), plant.dt, rtol=0.0, atol=1e-9):
        raise ValueError(f"grid spacing must equal the plant step {plant.dt}")
    expected = thresholds_from_triggers(thrust_trigger, surface_trigger)
    if tuple(controller.thresholds) != tuple(expected):
        raise ValueError(f"controller thresholds {tuple(controller.thresholds)} do not match "
                         f"the triggers {tuple(expected)}")
    if inputs is None:
        for name, arr in zip(("d_v", "d_w"), disturbances):
            if arr.shape[:2] != (n_steps, n):
                raise ValueError(f"{name} must be ({n_steps}, {n}, 3), got {arr.shape}")
    if recorder is None:
        recorder = ArrayRecorder(n_steps, n)
    blocks = _Blocks(n_steps, controller, disturbances, state_bands, inputs, broadcast)
    blocks.load(0)
    monitor = BandMonitor(blocks.bands)
    held_t = np.zeros(n) if thrust0 is None else np.array(thrust0, dtype=float).reshape(n)
    held_d = np.zeros((n, 3)) if surf0 is None else np.array(surf0, dtype=float).reshape(n, 3)
    obs = plant.reset(x0, held_t.copy(), held_d.copy())
    controller.reset()
    effects = None
    if sensors is not None or actuator_links is not None:
        effects = _Effects(recorder, sensors, actuator_links, held_t, held_d)
    args = (plant, controller, thrust_trigger, surface_trigger, grid, blocks,
            recorder, on_step, stop_on_band_exit, monitor, held_t, held_d, obs, effects)
    if isinstance(controller, LawRunner):
        if type(recorder) is not ArrayRecorder:
            raise ValueError("a user law needs an ArrayRecorder")
        return _run_split(*args)
    if _compiled_loop_applies(controller, recorder, n_steps, n):
        return _run_compiled(*args)
    return _run_python(*args)


#: Steps per block of inputs when the controller does not say (see run_closed_loop).
BLOCK_STEPS = 2000


class _Effects:
    """Sensors and the actuator links between the law and the plant, step by step in
    Python (only when one is on): the measured observation, and what the actuators hold."""

    def __init__(self, recorder, sensors, links, sent_t, sent_d):
        if type(recorder) is not ArrayRecorder:
            raise ValueError("sensors and network effects need an ArrayRecorder")
        self.rec, self.sensors, self.links = recorder, sensors, links
        self.sent_t, self.sent_d = sent_t, sent_d           # what the controller last sent
        self.act_t, self.act_d = sent_t.copy(), sent_d.copy()   # what the actuators hold
        if sensors is not None:
            sensors.reset()
            recorder.add_extra("meas", len(OBS_NAMES))
        if links is not None:
            links.reset()
            recorder.add_extra("sent", 4)
            recorder.add_extra("net_status", 2, np.int8)
            recorder.add_extra("net_deliver", 2)

    def measure(self, k, r, obs):
        """The observation the law sees at step k (row r of the recorder)."""
        if self.sensors is None:
            return obs
        meas = self.sensors.measure(k, obs)
        self.rec.extra["meas"][r] = meas
        return meas

    def deliver(self, k, r):
        """After the trigger of step k (row r): the packets through the links, the
        recorder's held columns set to what the actuators hold; returns (thrust, surfaces)
        for the plant."""
        if self.links is None:
            return self.sent_t, self.sent_d
        rec, ex = self.rec, self.rec.extra
        ex["sent"][r, :, 0], ex["sent"][r, :, 1:] = self.sent_t, self.sent_d
        self.links.transmit(k, rec.fired_thrust[r], rec.fired_surf[r], self.sent_t, self.sent_d,
                            self.act_t, self.act_d, ex["net_status"][r], ex["net_deliver"][r])
        rec.thrust_held[r], rec.surf_held[r] = self.act_t, self.act_d
        return self.act_t, self.act_d


class _Blocks:
    """The disturbances and state bands of a run, one block of steps at a time (and the
    controller handed its block when it holds fewer steps than the run)."""

    def __init__(self, n_steps, controller, disturbances, state_bands, inputs, broadcast=None):
        self.n_steps = n_steps
        self.broadcast, self.law = broadcast, controller
        if broadcast is not None:
            broadcast.reset()
        size = getattr(controller, "block_steps", None)
        # A controller holding the whole run keeps the error bands it was built with.
        self.controller = controller if size is not None and size < n_steps else None
        if inputs is None:
            if self.controller is None:
                size = n_steps

            def inputs(k0, k1):
                return (Disturbances(*(a[k0:k1] for a in disturbances)),
                        StateBands(*(a[k0:k1] for a in state_bands)), None)
        self.inputs = inputs
        self.size = max(1, min(n_steps, size or BLOCK_STEPS))
        self.k0, self.end = 0, 0

    def load(self, k):
        """Make step k's block current: (its first step, disturbances, state bands)."""
        self.k0, self.end = k, min(self.n_steps, k + self.size)
        self.dist, self.bands, refs = self.inputs(self.k0, self.end)
        if self.controller is not None:
            self.controller.load_block(self.k0, self.bands, refs)
        if self.broadcast is not None:
            arrive = self.law.broadcast[2]
            arrive[:self.end - self.k0] = self.broadcast.arrivals(self.k0, self.end)
        return self.k0, self.dist, self.bands


def _compiled_loop_applies(controller, recorder, n_steps, n) -> bool:
    """The compiled per-step core needs the controller's kernel and an ArrayRecorder
    with room for the run or a block handler (it writes the recorder's arrays directly)."""
    return (hasattr(controller, "kernel_data") and type(recorder) is ArrayRecorder
            and (recorder.t.shape[0] >= n_steps or recorder.on_full is not None)
            and recorder.obs.shape[1:] == (n, len(OBS_NAMES))
            and recorder.signals.shape[1:] == np.shape(controller.signals) == (n, N_SIGNALS)
            and np.shape(controller.margins) == (n, 4))


def _run_python(plant, controller, thrust_trigger, surface_trigger, grid, blocks,
                recorder, on_step, stop_on_band_exit, monitor, held_t, held_d, obs, effects):
    """The loop step by step in Python: any controller with compute(), any recorder."""
    n_steps, n = grid.shape[0], held_t.shape[0]
    (d_v, d_w), state_bands = blocks.dist, blocks.bands
    nan_t, nan_d = np.full(n, np.nan), np.full((n, 3), np.nan)
    no_fire = np.zeros(n, dtype=bool)

    def result(k, msg):
        return RunResult(k, obs, monitor, recorder, msg)

    for k in range(n_steps):
        t = grid[k]
        if k == blocks.end:
            _, (d_v, d_w), state_bands = blocks.load(k)
            monitor.bands, monitor.k0 = state_bands, k
        b = k - blocks.k0
        lo, hi = state_bands.lo[b], state_bands.hi[b]
        # 1. measure
        if not np.all(np.isfinite(obs)):
            i, j = _first_bad(~np.isfinite(obs))
            msg, uav, var, val = _obs_stop(i, j, obs, k, t)
            recorder.record(k, t, obs, nan_t, nan_d, held_t, held_d, no_fire, no_fire,
                            np.full_like(controller.signals, np.nan), np.full((n, 4), np.nan),
                            np.full((n, 4), np.nan), lo, hi)
            raise _stop(msg, uav, var, t, val, k, result(k + 1, msg))
        # 2. band monitor
        smargin = monitor.check(k, obs).copy()
        if stop_on_band_exit and np.any(smargin <= 0.0):
            i, j = _first_bad(smargin <= 0.0)
            msg, uav, var, val = _band_stop(i, j, obs, state_bands, b, k, t)
            recorder.record(k, t, obs, nan_t, nan_d, held_t, held_d, no_fire, no_fire,
                            np.full_like(controller.signals, np.nan), np.full((n, 4), np.nan),
                            smargin, lo, hi)
            raise _stop(msg, uav, var, t, val, k, result(k + 1, msg))
        # 3. control (on the measured observation)
        meas = obs if effects is None else effects.measure(k, recorder.row(k), obs)
        cmd_t, cmd_d = controller.compute(k, t, meas, held_t, held_d)
        dmargin = controller.margins
        if np.any(~(dmargin > 0.0)):
            i, j = _first_bad(~(dmargin > 0.0))
            msg, uav, var, val = _domain_stop(i, j, controller.signals, k, t)
            recorder.record(k, t, obs, cmd_t, cmd_d, held_t, held_d, no_fire, no_fire,
                            controller.signals, dmargin, smargin, lo, hi)
            raise _stop(msg, uav, var, t, val, k, result(k + 1, msg))
        bad_t, bad_d = ~np.isfinite(cmd_t), ~np.isfinite(cmd_d)
        if np.any(bad_t) or np.any(bad_d):
            i, j = (int(np.argmax(bad_t)), -1) if np.any(bad_t) else _first_bad(bad_d)
            msg, uav, var, val = _command_stop(i, j, cmd_t, cmd_d, k, t)
            recorder.record(k, t, obs, cmd_t, cmd_d, held_t, held_d, no_fire, no_fire,
                            controller.signals, dmargin, smargin, lo, hi)
            raise _stop(msg, uav, var, t, val, k, result(k + 1, msg))
        # 4-5. trigger and hold
        f_t = fires(thrust_trigger, cmd_t, held_t, k == 0)
        f_d = fires(surface_trigger, cmd_d, held_d, k == 0)
        hold(f_t, cmd_t, held_t)
        hold(f_d, cmd_d, held_d)
        # 6. record
        recorder.record(k, t, obs, cmd_t, cmd_d, held_t, held_d, f_t, f_d,
                        controller.signals, dmargin, smargin, lo, hi)
        act_t, act_d = (held_t, held_d) if effects is None else effects.deliver(k, k - recorder.start)
        if on_step is not None:
            on_step(k, t, obs, act_t, act_d, f_t, f_d)
        # 7. plant
        obs = plant.step(act_t, act_d, d_v[b], d_w[b])
    return RunResult(n_steps, obs, monitor, recorder, None)


def _as_observation(obs, shape) -> np.ndarray:
    """A plant's observation as float64 of ``shape`` (N, 15); ValueError for another shape."""
    obs = np.asarray(obs, dtype=np.float64)
    if obs.shape != shape:
        raise ValueError(f"the plant returned an observation of shape {obs.shape}, expected {shape}")
    return obs


def _trigger_array(thrust_trigger, surface_trigger) -> np.ndarray:
    """The two rules as the compiled cores take them: (kind, a_rel, a_abs) twice."""
    return np.array([thrust_trigger.kind, thrust_trigger.a_rel, thrust_trigger.a_abs,
                     surface_trigger.kind, surface_trigger.a_rel, surface_trigger.a_abs], dtype=float)


def _steps(n_steps, blocks, mon, rec):
    """For each step k: (k, its row b in the block, its recorder row r, the block's
    disturbances, state bands and bands lo | hi (B, N, 8)), loading each block as it starts
    (and handing the monitor its bands)."""
    block = rec.t.shape[0]
    for k0 in range(0, n_steps, blocks.size):
        if k0:
            blocks.load(k0)
        dist, state_bands = blocks.dist, blocks.bands
        mon.bands, mon.k0 = state_bands, k0
        bands = np.concatenate([state_bands.lo, state_bands.hi], axis=2)
        for k in range(k0, blocks.end):
            r = k - rec.start
            if r >= block:
                r = rec.row(k)
            yield k, k - k0, r, dist, state_bands, bands


def _run_compiled(plant, controller, thrust_trigger, surface_trigger, grid, blocks,
                  recorder, on_step, stop_on_band_exit, monitor, held_t, held_d, obs, effects):
    """The same loop with steps 1-6 in :func:`step_core`; plant.step stays in Python."""
    n_steps, n = grid.shape[0], held_t.shape[0]
    rec, mon = recorder, monitor
    trig = _trigger_array(thrust_trigger, surface_trigger)
    ctrl = controller.kernel_data(grid)
    head = (grid, trig, bool(stop_on_band_exit), ctrl)
    recs = (mon._f, mon._i, rec.t, rec._f, rec._b)
    shape, f64 = (n, len(OBS_NAMES)), np.dtype(np.float64)
    for k, b, r, (d_v, d_w), state_bands, bands in _steps(n_steps, blocks, mon, rec):
        if obs.dtype is not f64 or obs.shape != shape:         # (rare: the check inline, the cast not)
            obs = _as_observation(obs, shape)
        if effects is None:
            code, i, j = step_core(k, b, r, obs, obs, held_t, held_d, *head, bands, *recs)   # (exact sensors)
            act_t, act_d = held_t, held_d
        else:
            meas = effects.measure(k, r, obs)
            code, i, j = step_core(k, b, r, obs, meas, held_t, held_d, *head, bands, *recs)
            act_t, act_d = (held_t, held_d) if code else effects.deliver(k, r)
        rec.n = k + 1
        if code:
            raise _core_stop(code, i, j, k, grid[k], b, r, obs, state_bands, controller, rec, mon)
        if on_step is not None:
            on_step(k, grid[k], obs, act_t, act_d, rec.fired_thrust[r], rec.fired_surf[r])
        obs = plant.step(act_t, act_d, d_v[b], d_w[b])
    mon.steps = n_steps
    return RunResult(n_steps, obs, mon, rec, None)


def _core_stop(code, i, j, k, t, b, r, obs, state_bands, controller, rec, mon):
    """The SimulationStopped of a compiled core's stop code at step k (recorder row r)."""
    mon.steps = k if code == STOP_OBS else k + 1
    if code == STOP_OBS:
        msg, uav, var, val = _obs_stop(i, j, obs, k, t)
    elif code == STOP_BAND:
        msg, uav, var, val = _band_stop(i, j, obs, state_bands, b, k, t)
    elif code == STOP_DOMAIN:
        msg, uav, var, val = _domain_stop(i, j, controller.signals, k, t)
    else:
        msg, uav, var, val = _command_stop(i, j, rec.thrust_cmd[r], rec.surf_cmd[r], k, t)
        name = getattr(controller, "name", None)
        msg = msg if name in (None, "ptetc", "baseline") else f"law {name}: {msg}"
    return _stop(msg, uav, var, t, val, k, RunResult(k + 1, obs, mon, rec, msg))


def _run_split(plant, law, thrust_trigger, surface_trigger, grid, blocks,
               recorder, on_step, stop_on_band_exit, monitor, held_t, held_d, obs, effects):
    """The loop for a user law (:class:`ptetc_fdm.sim.userlaw.LawRunner`): steps 1-2 in
    :func:`measure_core`, the law in Python, steps 3-6 in :func:`command_core`; or, for a
    law that offers a compiled kernel (``Controller.kernel``, no broadcast network), steps
    1-6 in one compiled call of :func:`kernel_core`."""
    n_steps, n = grid.shape[0], held_t.shape[0]
    rec, mon = recorder, monitor
    trig = _trigger_array(thrust_trigger, surface_trigger)
    sobe = bool(stop_on_band_exit)
    links = effects is not None and effects.links is not None
    law.begin(held_t, held_d, effects.act_t if links else held_t, effects.act_d if links else held_d, rec)
    signals, margins, dt = law.signals, law.margins, float(plant.dt)
    mon_f, mon_i, rec_t, rec_f, rec_b = mon._f, mon._i, rec.t, rec._f, rec._b
    compiled = law.kernel() if law.broadcast is None else None
    if compiled is not None:
        core, data = kernel_core(compiled[0]), compiled[1]
        thrust, delta = np.zeros(n), np.zeros((n, 3))
        sig_values = law.law.signal_values
        sig_rec = rec.extra["law"] if "law" in rec.extra else np.zeros(rec.t.shape + (n, 0))
    shape, f64 = (n, len(OBS_NAMES)), np.dtype(np.float64)
    for k, b, r, (d_v, d_w), state_bands, bands in _steps(n_steps, blocks, mon, rec):
        if obs.dtype is not f64 or obs.shape != shape:         # (rare: the check inline, the cast not)
            obs = _as_observation(obs, shape)
        meas = obs if effects is None else effects.measure(k, r, obs)
        try:
            if compiled is not None:
                try:
                    code, i, j = core(k, b, r, obs, meas, held_t, held_d, grid, trig, sobe, data, bands,
                                      mon_f, mon_i, rec_t, rec_f, rec_b, thrust, delta, signals, margins,
                                      sig_values, sig_rec)
                except Exception as exc:            # (raised inside the law's kernel)
                    law.failed(exc, k, grid[k])
            else:
                code, i, j = measure_core(k, b, r, obs, held_t, held_d, grid, sobe, bands,
                                          mon_f, mon_i, rec_t, rec_f, rec_b)
                if code == STEP_OK:
                    thrust, delta = law.command(k, grid[k], meas, b, r, dt)
                    code, i, j = command_core(k, r, thrust, delta, signals, margins, held_t, held_d,
                                              trig, True, rec_f, rec_b)
        except SimulationStopped as exc:              # the law's own stop or fault (LawFailed)
            rec.n = mon.steps = k + 1
            rec.thrust_cmd[r], rec.surf_cmd[r], rec.signals[r], rec.domain_margin[r] = (np.nan,) * 4
            if "law" in rec.extra:
                rec.extra["law"][r] = np.nan
            raise _stop(str(exc), None, "law", grid[k], float("nan"), k,
                        RunResult(k + 1, obs, mon, rec, str(exc))) from None
        rec.n = k + 1
        if code:
            raise _core_stop(code, i, j, k, grid[k], b, r, obs, state_bands, law, rec, mon)
        act_t, act_d = (held_t, held_d) if effects is None else effects.deliver(k, r)
        if on_step is not None:
            on_step(k, grid[k], obs, act_t, act_d, rec.fired_thrust[r], rec.fired_surf[r])
        obs = plant.step(act_t, act_d, d_v[b], d_w[b])
    mon.steps = n_steps
    return RunResult(n_steps, obs, mon, rec, None)


_KERNEL_CORES: dict = {}


def kernel_core(law_kernel):
    """Steps 1-6 compiled around a law's own kernel (``Controller.kernel``): one function
    per law kernel, compiled on its first use in a process (not cached on disk: ~2 s).

    ``law_kernel(k, t, meas, sent_thrust, sent_surfaces, thrust, surfaces, signal_values,
    data)`` writes the commands into thrust (N,) and surfaces (N, 3) and the law's
    signals into signal_values (N, S); data is the law's tuple of arrays (its state)."""
    core = _KERNEL_CORES.get(law_kernel)
    if core is not None:
        return core

    def core(k, b, r, obs, meas, held_t, held_d, grid, trig, sobe, data, bands, mon_f, mon_i,
             rec_t, rec_f, rec_b, thrust, delta, signals, margins, sig_values, sig_rec):
        code, i, j = measure_core(k, b, r, obs, held_t, held_d, grid, sobe, bands,
                                  mon_f, mon_i, rec_t, rec_f, rec_b)
        if code != STEP_OK:
            return code, i, j
        law_kernel(k, grid[k], meas, held_t, held_d, thrust, delta, sig_values, data)
        for u in range(sig_values.shape[0]):
            for q in range(sig_rec.shape[2]):
                sig_rec[r, u, q] = sig_values[u, q]
        return command_core(k, r, thrust, delta, signals, margins, held_t, held_d, trig, True,
                            rec_f, rec_b)

    import numba
    core = numba.njit(nogil=True, error_model="numpy")(core)
    _KERNEL_CORES[law_kernel] = core
    return core


# Codes of step_core: the step went through, or the reason it stopped.
STEP_OK, STOP_OBS, STOP_BAND, STOP_DOMAIN, STOP_COMMAND = 0, 1, 2, 3, 4
_BAND_COLS = np.array(BAND_OBS_COLUMNS, dtype=np.int64)
_SIG_T, _SIG_D = SIGNAL_NAMES.index("T_cmd_N"), SIGNAL_NAMES.index("da_cmd_rad")


@kernel
def step_core(k, b, r, obs, meas, held_t, held_d, grid, trig, stop_on_band_exit, ctrl,
              bands, mon_f, mon_i, rec_t, rec_f, rec_b):
    """Steps 1-6 of the loop for grid step k, compiled: :func:`measure_core`, the law
    (:func:`ptetc_fdm.control.ptetc.kernel_step` on the controller's ``kernel_data()``)
    and :func:`command_core`. obs is the true observation (recorded, and checked against
    the bands), meas what the law sees (the sensors' measurement of it). Returns
    (code, i, j): STEP_OK, or the stop and the first UAV i and variable j at fault
    (j = -1: the thrust command)."""
    code, i, j = measure_core(k, b, r, obs, held_t, held_d, grid, stop_on_band_exit, bands,
                              mon_f, mon_i, rec_t, rec_f, rec_b)
    if code != STEP_OK:
        return code, i, j
    thrust, delta, signals, margins = kernel_step(b, meas, held_t, held_d, *ctrl)
    return command_core(k, r, thrust, delta, signals, margins, held_t, held_d, trig, False,
                        rec_f, rec_b)


@kernel
def measure_core(k, b, r, obs, held_t, held_d, grid, stop_on_band_exit, bands, mon_f, mon_i,
                 rec_t, rec_f, rec_b):
    """Steps 1-2 for grid step k, compiled: row r of the recorder started (time, obs, held
    values, bands), the observation checked finite and against the state bands.
    bands (B, N, 8) are the state bands lo | hi of the current block, whose row b is step
    k; mon_f, mon_i the BandMonitor's buffers, rec_t, rec_f, rec_b the ArrayRecorder's.
    Returns (code, i, j) as :func:`step_core`."""
    t = grid[k]
    n = obs.shape[0]
    n_obs = obs.shape[1]
    c_tc, c_th, c_sh = n_obs, n_obs + 4, n_obs + 5
    c_sig = n_obs + 8
    n_sig = rec_f.shape[2] - 24 - n_obs
    c_sm, c_lo = c_sig + n_sig + 4, c_sig + n_sig + 8
    rec_t[r] = t
    for i in range(n):
        for j in range(n_obs):
            rec_f[r, i, j] = obs[i, j]
        rec_f[r, i, c_th] = held_t[i]
        for j in range(3):
            rec_f[r, i, c_sh + j] = held_d[i, j]
        rec_b[r, i, 0] = False
        rec_b[r, i, 1] = False
        for j in range(8):
            rec_f[r, i, c_lo + j] = bands[b, i, j]
    # 1. measure
    for i in range(n):
        for j in range(n_obs):
            if not np.isfinite(obs[i, j]):
                rec_f[r, :, c_tc:c_th] = np.nan      # commands
                rec_f[r, :, c_sig:c_lo] = np.nan     # signals and both margins
                return STOP_OBS, i, j
    # 2. band monitor
    for i in range(n):
        for j in range(4):
            x = obs[i, _BAND_COLS[j]]
            m = np.minimum(x - bands[b, i, j], bands[b, i, 4 + j] - x)
            mon_f[i, j, 1] = m
            rec_f[r, i, c_sm + j] = m
            if not m > 0.0:
                mon_i[i, j, 0] += 1
            if m < mon_f[i, j, 0]:
                mon_f[i, j, 0] = m
                mon_i[i, j, 1] = k
    if stop_on_band_exit:
        for i in range(n):
            for j in range(4):
                if mon_f[i, j, 1] <= 0.0:
                    rec_f[r, :, c_tc:c_th] = np.nan
                    rec_f[r, :, c_sig:c_sm] = np.nan
                    return STOP_BAND, i, j
    return STEP_OK, 0, 0


@kernel
def command_core(k, r, thrust, delta, signals, margins, held_t, held_d, trig, command_signals,
                 rec_f, rec_b):
    """Steps 3-6 for grid step k after the law, compiled: the commands thrust (N,), delta
    (N, 3), the law's signals (N, S) and domain margins (N, 4) into row r (with
    ``command_signals`` the commands also into the signals T_cmd_N, da/de/dr_cmd_rad),
    checked (margins > 0, commands finite), then trigger, hold and the row's held values
    and events. Returns (code, i, j) as :func:`step_core`."""
    n = held_t.shape[0]
    n_obs = rec_f.shape[2] - 24 - signals.shape[1]
    c_tc, c_sc, c_th, c_sh = n_obs, n_obs + 1, n_obs + 4, n_obs + 5
    c_sig = n_obs + 8
    n_sig = signals.shape[1]
    c_dm = c_sig + n_sig
    if command_signals:
        for i in range(n):
            signals[i, _SIG_T] = thrust[i]
            for j in range(3):
                signals[i, _SIG_D + j] = delta[i, j]
    for i in range(n):
        rec_f[r, i, c_tc] = thrust[i]
        for j in range(3):
            rec_f[r, i, c_sc + j] = delta[i, j]
        for j in range(n_sig):
            rec_f[r, i, c_sig + j] = signals[i, j]
        for j in range(4):
            rec_f[r, i, c_dm + j] = margins[i, j]
    for i in range(n):
        for j in range(4):
            if not margins[i, j] > 0.0:
                return STOP_DOMAIN, i, j
    for i in range(n):
        if not np.isfinite(thrust[i]):
            return STOP_COMMAND, i, -1
    for i in range(n):
        for j in range(3):
            if not np.isfinite(delta[i, j]):
                return STOP_COMMAND, i, j
    # 4-5. trigger and hold
    first = k == 0
    f_t = fires(TriggerSpec(int(trig[0]), trig[1], trig[2]), thrust, held_t, first)
    f_d = fires(TriggerSpec(int(trig[3]), trig[4], trig[5]), delta, held_d, first)
    hold(f_t, thrust, held_t)
    hold(f_d, delta, held_d)
    # 6. record
    for i in range(n):
        rec_f[r, i, c_th] = held_t[i]
        for j in range(3):
            rec_f[r, i, c_sh + j] = held_d[i, j]
        rec_b[r, i, 0] = f_t[i]
        rec_b[r, i, 1] = f_d[i]
    return STEP_OK, 0, 0


def _band_message(i, j, obs, bands: StateBands, b, k, t):
    """(bands: the block's, whose row b is step k)"""
    name, unit, scale = _DISPLAY[j]
    x = obs[i, BAND_OBS_COLUMNS[j]] * scale
    lo, hi = bands.lo[b, i, j] * scale, bands.hi[b, i, j] * scale
    return (f"UAV {i + 1}: {name} = {x:.6g} {unit} left its band ({lo:.6g}, {hi:.6g}) {unit} "
            f"at t = {t:.3f} s (step {k})")
