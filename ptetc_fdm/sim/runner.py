"""`ptetc run`: a scenario file to a closed-loop run and its directory of results.

    build(scenario) -> Setup      every object of the run, sampled on the time grid
    run(setup, out)  -> summary   fly it; write log.csv, events.csv, meta.json,
                                  summary.json and figures/, whatever happens
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft.limits import plausible_limits
from ptetc_fdm.aircraft.params import AircraftParams, coefficient_file, load_actuators, load_extras, load_params
from ptetc_fdm.analysis.summary import KEPT_COLUMNS
from ptetc_fdm.control import gains as G
from ptetc_fdm.control import laws as L
from ptetc_fdm.control import ptetc as P
from ptetc_fdm.control.interface import ActuatorLimits, LawSetup
from ptetc_fdm.control.law_types import SIGNAL_NAMES
from ptetc_fdm.control.rbf import grid_net
from ptetc_fdm.control.triggers import TriggerSpec, make_trigger
from ptetc_fdm.errors import ConfigError, RunInterrupted, SimulationStopped, first_line, raise_all
from ptetc_fdm.plants import OBS_NAMES, make_plant
from ptetc_fdm.provenance import provenance
from ptetc_fdm.sim.blocks import ForkedBlocks, InlineBlocks, can_fork, shared_array
from ptetc_fdm.sim.record import (MAX_VALUE_BYTES, format_events, format_table, open_for_writing, read_back,
                                  write_table_csv)
from ptetc_fdm.scenario.envelope import check_envelope
from ptetc_fdm.scenario.references import AttitudeReference, SpeedReference, signal
from ptetc_fdm.scenario.schema import DEG, Scenario, disturbance_error
from ptetc_fdm.sim.effects import NETWORK_EVENT_COLUMNS, Effects, build_effects, network_events_bytes
from ptetc_fdm.sim.effects import log_columns as effect_columns
from ptetc_fdm.sim.finish import Kept, kept_rows, started
from ptetc_fdm.sim.loop import BLOCK_STEPS, ArrayRecorder, run_closed_loop
from ptetc_fdm.sim.rundir import RunDirectory
from ptetc_fdm.sim.signals import StopSignals
from ptetc_fdm.sim.userlaw import LawRunner
from ptetc_fdm.world.wind import SERIES_COLUMNS, SERIES_DESCRIPTIONS
from ptetc_fdm.yamlfile import MAX_MAGNITUDE

REF_COLUMNS = ("V_d_mps", "V_d_dot_mps2", "phi_d_rad", "theta_d_rad", "psi_d_rad")
BAND_COLUMNS = ("V_lo_mps", "V_hi_mps", "phi_lo_rad", "phi_hi_rad",
                "theta_lo_rad", "theta_hi_rad", "psi_lo_rad", "psi_hi_rad")
HELD_COLUMNS = ("Tx_held_N", "da_held_rad", "de_held_rad", "dr_held_rad")
#: log.csv's last columns when the aircraft has actuators (and only then).
APPLIED_COLUMNS = ("Tx_applied_N", "da_applied_rad", "de_applied_rad", "dr_applied_rad")
EVENT_COLUMNS = ("t_s", "uav", "channel", "Tx_N", "da_rad", "de_rad", "dr_rad")
#: Unit and meaning of the log.csv columns besides OBS_NAMES and SIGNAL_NAMES
#: (docs/data-dictionary.md), and of the events.csv columns.
LOG_DESCRIPTIONS = {
    "t_s": ("s", "time of the control step, k dt"),
    "uav": ("1", "UAV number, 1..N"),
    "V_d_mps": ("m/s", "speed command V_d of the reference"),
    "V_d_dot_mps2": ("m/s^2", "its time derivative"),
    "phi_d_rad": ("rad", "roll command"),
    "theta_d_rad": ("rad", "pitch command"),
    "psi_d_rad": ("rad", "yaw command"),
    "V_lo_mps": ("m/s", "speed band, lower limit (uavs[i].bands.speed_mps)"),
    "V_hi_mps": ("m/s", "speed band, upper limit"),
    "phi_lo_rad": ("rad", "roll band, lower limit"),
    "phi_hi_rad": ("rad", "roll band, upper limit"),
    "theta_lo_rad": ("rad", "pitch band, lower limit"),
    "theta_hi_rad": ("rad", "pitch band, upper limit"),
    "psi_lo_rad": ("rad", "yaw band, lower limit"),
    "psi_hi_rad": ("rad", "yaw band, upper limit"),
    "Tx_held_N": ("N", "thrust applied over the step (the last value sent)"),
    "da_held_rad": ("rad", "aileron applied over the step"),
    "de_held_rad": ("rad", "elevator applied over the step"),
    "dr_held_rad": ("rad", "rudder applied over the step"),
    "Tx_applied_N": ("N", "with actuators or a propulsion section only: thrust the actuator delivers at t_s "
                          "(with a propulsion section: the engine's, through the throttle mapping; "
                          "docs/aerosonde.md) (the *_held_* columns are then the commands; docs/actuators.md)"),
    "da_applied_rad": ("rad", "with actuators only: aileron position at t_s (with a propulsion section: "
                              "the aileron held)"),
    "de_applied_rad": ("rad", "with actuators only: elevator position at t_s (with a propulsion section: "
                              "the elevator held)"),
    "dr_applied_rad": ("rad", "with actuators only: rudder position at t_s (with a propulsion section: "
                              "the rudder held)"),
}
EVENT_DESCRIPTIONS = {
    "t_s": ("s", "time of the transmission"),
    "uav": ("1", "UAV number, 1..N"),
    "channel": ("", "'thrust' or 'surfaces'"),
    "Tx_N": ("N", "thrust sent (blank on a surfaces row)"),
    "da_rad": ("rad", "aileron sent (blank on a thrust row)"),
    "de_rad": ("rad", "elevator sent (blank on a thrust row)"),
    "dr_rad": ("rad", "rudder sent (blank on a thrust row)"),
}


class Setup(NamedTuple):
    """Every object of a run. ``inputs(k0, k1)`` gives the disturbances, state bands and
    references of steps k0..k1-1 (a run asks for them block by block); ``refs``,
    ``bands`` and ``disturbances`` sample them on the whole grid when asked."""

    scenario: Scenario
    params: AircraftParams
    plant_kind: str
    environment: str
    grid: np.ndarray
    inputs: "RunInputs"
    thrust_trigger: TriggerSpec
    surface_trigger: TriggerSpec
    controller: P.PTETCController
    #: The aircraft's actuators (aircraft.actuators.Actuators), None for an ideal aircraft.
    actuators: object = None
    effects: Effects | None = None          # sensors and network (sim.effects)
    #: The aircraft's motor and propeller (aircraft.propulsion.Propulsion), None: an ideal thrust.
    propulsion: object = None

    @property
    def logs_applied(self) -> bool:
        """log.csv has the *_applied_* columns: with actuators, or with a propulsion section
        (the engine's thrust)."""
        return self.actuators is not None or self.propulsion is not None

    @property
    def refs(self) -> P.ReferenceSamples:
        return sample_references(self.scenario, self.grid)

    @property
    def bands(self) -> P.StateBands:
        return self.inputs(0, self.grid.shape[0])[1]

    @property
    def disturbances(self) -> tuple:
        return self.inputs(0, self.grid.shape[0])[0]


def _config_error(scenario: Scenario, field: str, err: Exception) -> ConfigError:
    sub = getattr(err, "field", "")
    return ConfigError(scenario.source, field + (f".{sub}" if sub else ""), getattr(err, "reason", str(err)))


def sample_references(scenario: Scenario, grid: np.ndarray) -> P.ReferenceSamples:
    ref = scenario.reference
    try:
        v, vdot = SpeedReference.from_signal(signal(ref.speed_mps, "speed_mps")).sample(grid)
    except ValueError as err:
        raise ConfigError(scenario.source, "reference.speed_mps", getattr(err, "reason", str(err))) from None
    try:
        att, attdot = AttitudeReference(**ref.attitude_deg, scale=DEG).sample(grid)
    except ValueError as err:
        raise ConfigError(scenario.source, "reference.attitude_deg", getattr(err, "reason", str(err))) from None
    return P.ReferenceSamples(v, vdot, att, attdot)


def sample_bands(scenario: Scenario, grid: np.ndarray, refs: P.ReferenceSamples | None = None) -> P.StateBands:
    """The true-state bands (K, N, 4) over (V, roll, pitch, yaw), SI. Raises every band's
    problem at once; with ``refs``, each band must also hold the reference (lo < x_d < hi),
    and with stop_on_band_exit the initial state (the run would stop at its first step)."""
    k, n = grid.shape[0], scenario.n_uav
    out = [np.empty((k, n, 4)) for _ in range(4)]
    problems = []
    for i, uav in enumerate(scenario.uavs):
        starts = (("V_mps", uav.V_mps), ("phi_deg", uav.phi_deg), ("theta_deg", uav.theta_deg),
                  ("psi_deg", uav.psi_deg))
        for j, band in enumerate(uav.bands.bands()):
            field = f"uavs[{i}].bands.{band.name}"
            try:
                lo, hi, lo_dot, hi_dot = band.sample(grid)
            except ValueError as err:
                problems.append(ConfigError(scenario.source, field, getattr(err, "reason", str(err))))
                continue
            for arr, val in zip(out, (lo, hi, lo_dot, hi_dot)):
                arr[:, i, j] = val
            scale = 1.0 if j == 0 else DEG              # bands in SI, the file in m/s and deg
            (name, x0) = starts[j]
            # (only the block that starts the run: a run samples its bands block by block)
            if scenario.stop_on_band_exit and k and grid[0] == 0.0 and not lo[0] < x0 * scale < hi[0]:
                problems.append(ConfigError(
                    scenario.source, f"uavs[{i}].{name}",
                    f"{x0:g} is outside its band ({lo[0] / scale:g}, {hi[0] / scale:g}) at t = 0: the run "
                    "would stop at its first step (stop_on_band_exit)"))
            if refs is not None:
                x_d = refs.V_d if j == 0 else refs.att_d[:, j - 1]
                outside = np.flatnonzero(~((lo < x_d) & (x_d < hi)))
                if outside.size:
                    m = outside[0]
                    problems.append(ConfigError(
                        scenario.source, field,
                        f"the reference {x_d[m] / scale:g} is outside the band ({lo[m] / scale:g}, "
                        f"{hi[m] / scale:g}) at t = {grid[m]:g} s"))
    raise_all(problems)
    return P.StateBands(*out)


def _attempt(problems: list, fn, *args):
    """fn(*args), or None with its ConfigError kept in ``problems``: every independent part
    of a run is checked, and all their problems reported at once."""
    try:
        return fn(*args)
    except ConfigError as err:
        problems.append(err)
        return None


class RunInputs:
    """The disturbances (d_v, d_w), state bands and references of a scenario for grid
    steps k0..k1-1: ``inputs(k0, k1) -> ((d_v, d_w), StateBands, ReferenceSamples)``,
    sampled when asked (the same values as on the whole grid, row for row). Raises
    ConfigError with every problem of those steps."""

    def __init__(self, scenario: Scenario, grid: np.ndarray):
        self.scenario, self.grid = scenario, grid
        self.model = self.model_error = None
        try:
            self.model = scenario.disturbance_model()
        except ConfigError as err:           # said with the other problems of a block
            self.model_error = err

    def __call__(self, k0: int, k1: int):
        grid = self.grid[k0:k1]
        problems = []
        refs = _attempt(problems, sample_references, self.scenario, grid)
        bands = _attempt(problems, sample_bands, self.scenario, grid, refs)
        dist = _attempt(problems, self._disturbances, grid)
        raise_all(problems)
        return dist, bands, refs

    def _disturbances(self, grid: np.ndarray) -> tuple:
        if self.model_error is not None:
            raise self.model_error
        try:
            return self.model.sample(grid)
        except ValueError as err:
            raise disturbance_error(self.scenario.source, err) from None


def _check_blocks(scenario: Scenario, inputs: RunInputs, controller) -> None:
    """Sample every block of the run once (each state band and, for the prescribed-time
    law, each error band over the whole run), so that bad values are refused here, not
    part-way through a run."""
    n_steps = inputs.grid.shape[0]
    size = getattr(controller, "block_steps", BLOCK_STEPS)
    if size >= n_steps:
        return
    for k0 in list(range(size, n_steps, size)) + [0]:        # and back to the first block
        _, bands, refs = inputs(k0, min(n_steps, k0 + size))
        if hasattr(controller, "load_block"):
            try:
                controller.load_block(k0, bands, refs)
            except ValueError as err:
                raise _config_error(scenario, "controller", err) from None


def gain_schedule(scenario: Scenario) -> G.GainSchedule:
    spec = scenario.controller
    try:
        base = G.make_gains(scenario.n_uav, **spec.gains.model_dump())
    except ValueError as err:
        raise _config_error(scenario, "controller.gains", err) from None
    try:
        switches = [G.Switch(s.t_s, s.uav - 1, s.gain, s.value) for s in spec.switches]
        return G.GainSchedule(base, switches)
    except ValueError as err:
        raise _config_error(scenario, "controller.switches", err) from None


def triggers(scenario: Scenario, kind: str | None = None) -> tuple[TriggerSpec, TriggerSpec]:
    """The thrust and surface rules (thresholds in SI: N and rad)."""
    tr = scenario.triggers
    kind = kind or tr.kind
    return (make_trigger(kind, tr.thrust_N.a_rel, tr.thrust_N.a_abs),
            make_trigger(kind, tr.surfaces_deg.a_rel, tr.surfaces_deg.a_abs * DEG))


def build(scenario: Scenario, plant: str | None = None, trigger: str | None = None,
          environment: str | None = None, law: str | None = None) -> Setup:
    """Every object of a closed-loop run; raises ConfigError naming the field at fault.

    ``law`` (a law's name, docs/controllers.md) overrides controller.law (the Setup's
    scenario then carries the law used). The baseline with ``sampling: periodic`` is sampled every
    step unless ``trigger`` is given explicitly."""
    if scenario.controller is None:
        raise ConfigError(scenario.source, "controller", "a closed-loop run needs a controller section")
    if law is not None and law != scenario.controller.law:
        # (a built-in law instead of a user law: the user law's params are not its own)
        scenario = scenario.with_changes(
            controller={**scenario.controller.model_dump(), "law": law, **({"params": {}} if law in L.BUILTIN else {})})
    spec = scenario.controller
    if spec.law in L.BUILTIN and spec.params:
        raise ConfigError(scenario.source, "controller.params", f"law {spec.law} takes no params (its "
                          "settings are the controller section's own fields)")
    if spec.law == "baseline" and trigger is None and spec.baseline.sampling == "periodic":
        trigger = "periodic"
    grid = np.arange(scenario.n_steps) * scenario.dt_s
    problems = []
    params = _attempt(problems, load_params, coefficient_file(scenario.aircraft), scenario.rate_convention)
    # (load_params has checked the actuators section: no second report of its problems)
    actuators = None if params is None else _attempt(problems, _changed_actuators, scenario,
                                                     load_actuators(coefficient_file(scenario.aircraft)))
    propulsion = None if params is None else getattr(
        _attempt(problems, load_extras, coefficient_file(scenario.aircraft)), "propulsion", None)
    # the controller's copy of the aircraft (scenario.mismatch); the plant flies ``params``
    ctrl_params = params if params is None or scenario.mismatch is None \
        else scenario.mismatch.controller_params(params)
    _attempt(problems, check_wind, scenario, plant or scenario.plant)
    if propulsion is not None:      # an aircraft with a propeller: the commanded speeds must trim
        _attempt(problems, check_envelope, scenario, params, propulsion, grid)
    inputs = RunInputs(scenario, grid)
    _, bands, refs = _attempt(problems, inputs, 0, min(grid.shape[0], BLOCK_STEPS)) or (None,) * 3  # block 1
    top = _attempt(problems, scenario.graph)
    effects = _attempt(problems, build_effects, scenario, grid.shape[0], top, spec.law)
    thrust_tr, surf_tr = triggers(scenario, trigger)
    if spec.law not in L.BUILTIN:
        raise_all(problems)
        controller = _build_user_law(scenario, grid, inputs, ctrl_params, actuators, top, effects,
                                     thrust_tr, surf_tr)
        return Setup(scenario, params, plant or scenario.plant, environment or scenario.environment,
                     grid, inputs, thrust_tr, surf_tr, controller, actuators, effects, propulsion)
    if spec.law == "baseline":           # (it takes the references of the whole run)
        if spec.command_filter.enabled:
            problems.append(ConfigError(scenario.source, "controller.command_filter.enabled",
                                        "an option of law ptetc, not of the baseline"))
        raise_all(problems)
        controller = LawRunner(_build_baseline(scenario, ctrl_params, top, sample_references(scenario, grid),
                                               thrust_tr, surf_tr),
                               "baseline", P.thresholds_from_triggers(thrust_tr, surf_tr), np.nonzero(top.adjacency))
        _check_blocks(scenario, inputs, controller)
        return Setup(scenario, params, plant or scenario.plant, environment or scenario.environment,
                     grid, inputs, thrust_tr, surf_tr, controller, actuators, effects, propulsion)
    c = spec.constants
    schedule = _attempt(problems, gain_schedule, scenario)
    rbf_v = _attempt(problems, _rbf, scenario, "controller.rbf_speed", spec.rbf_speed)
    rbf_w = _attempt(problems, _rbf, scenario, "controller.rbf_rate", spec.rbf_rate)
    raise_all(problems)
    try:
        controller = P.build_controller(
            ctrl_params, P.Graph(top.adjacency, top.leader), schedule,
            G.LawConstants(c.mu, c.Tc_s, c.Tf_s, c.varsigma, c.iota), thrust_tr, surf_tr,
            refs, bands, scenario.dt_s, band_mapping=spec.band_mapping, rbf_v=rbf_v, rbf_w=rbf_w,
            surface_law=spec.surface_law, neighbour=spec.neighbour, filter_init=spec.filter_init,
            cross_term=spec.cross_term, gain_cap=spec.gain_cap, check_loop_gain=spec.check_loop_gain,
            cross_term_limit=spec.cross_term_limit_radps2,
            g_hat0=spec.initial_g_hat, lam_v0=spec.initial_lambda_v, lam_w0=spec.initial_lambda_w,
            graph_switches=effects.graph_switches)
    except ConfigError:
        raise
    except ValueError as err:
        raise _config_error(scenario, "controller", err) from None
    if spec.command_filter.enabled:
        controller = _command_filtered(scenario, controller, actuators)
    _check_blocks(scenario, inputs, controller)
    return Setup(scenario, params, plant or scenario.plant, environment or scenario.environment,
                 grid, inputs, thrust_tr, surf_tr, controller, actuators, effects, propulsion)


def _build_user_law(scenario: Scenario, grid, inputs, params, actuators, top, effects, thrust_tr, surf_tr):
    """controller.law named by the user (control.laws), built from its LawSetup, behind the
    loop's LawRunner."""
    spec = scenario.controller
    base_dir = Path(scenario.source).parent if scenario.source else None
    try:
        cls = L.resolve(spec.law, base_dir)
        validated = L.law_params(cls, spec.params, spec.law)
    except L.LawError as err:
        raise ConfigError(scenario.source, "controller." + (err.field or "law"), err.reason) from None
    if spec.command_filter.enabled:
        raise ConfigError(scenario.source, "controller.command_filter.enabled",
                          "an option of law ptetc, not of your own law (it sees setup.actuators)")
    graph = P.Graph(top.adjacency, top.leader)
    limits = None if actuators is None else ActuatorLimits(*(np.array(a, dtype=float) for a in
                                                             (actuators.lo, actuators.hi, actuators.rate)))
    setup = LawSetup(scenario.n_uav, scenario.dt_s, grid, graph, tuple(effects.graph_switches),
                     sample_references(scenario, grid), lambda k0, k1: inputs(k0, k1)[1], params,
                     limits, validated, spec.law, scenario.seed, (thrust_tr, surf_tr))
    try:
        law = cls(setup)
    except Exception as err:
        raise ConfigError(scenario.source, "controller.law", f"law {spec.law} failed to start: "
                          f"{type(err).__name__}: {first_line(err)}") from None
    union = sum((g.adjacency != 0.0).astype(float) for _, g in ((0.0, graph),) + setup.graph_switches)
    return LawRunner(law, spec.law, P.thresholds_from_triggers(thrust_tr, surf_tr), np.nonzero(union))


def _changed_actuators(scenario: Scenario, actuators):
    """The aircraft's actuators with the scenario's ``actuators`` changes."""
    if scenario.actuators is None:
        return actuators
    if actuators is None:
        raise ConfigError(scenario.source, "actuators",
                          f"the aircraft {scenario.aircraft!r} has no actuators section to change")
    return scenario.actuators.applied_to(actuators)


def _command_filtered(scenario: Scenario, law, actuators):
    """The law behind the command filter of controller.command_filter, with the limits of
    the aircraft's actuators section."""
    from ptetc_fdm.control.command_filter import CommandFilteredLaw

    if actuators is None:
        raise ConfigError(scenario.source, "controller.command_filter.enabled",
                          f"the aircraft {scenario.aircraft!r} has no actuators section (the limits)")
    return CommandFilteredLaw(law, actuators.lo, actuators.hi, actuators.rate, scenario.dt_s,
                              scenario.controller.command_filter.compensator_rate_ps)


def check_wind(scenario: Scenario, plant: str) -> None:
    """The wind section as the plant will fly it (its series file read and checked against
    the run's grid); JSBSim flies its own models: it refuses a series file and takes the
    turbulence scale lengths from the altitude, refusing given ones."""
    if plant == "jsbsim" and scenario.wind is not None and scenario.wind.series is not None:
        raise ConfigError(scenario.source, "wind.series", "JSBSim flies its own wind models, not a series "
                          "file (the analytic plant's): leave it null on --plant jsbsim")
    from ptetc_fdm.plants.jsbsim import MATCHED_SUBSTEPS, STANDARD_SUBSTEPS

    spec = scenario.wind_spec()
    # every step (JSBSim: every frame) of the run, where the plant samples it
    frames = max(MATCHED_SUBSTEPS, STANDARD_SUBSTEPS) if plant == "jsbsim" else 1
    bad = None if spec is None else spec.first_bad(scenario.dt_s, scenario.n_steps, frames, MAX_MAGNITUDE)
    if bad is not None:
        c, t, w = bad
        raise ConfigError(scenario.source, f"wind.steady_ned_mps[{c}]",
                          f"the wind towards {'NED'[c]} is {w:g} m/s at t = {t:.9g} s: not a finite number of "
                          f"magnitude at most {MAX_MAGNITUDE:g} over the run")
    if plant == "jsbsim" and spec is not None and spec.turbulence is not None \
            and spec.turbulence.scale_lengths_m is not None:
        raise ConfigError(scenario.source, "wind.turbulence.scale_lengths_m",
                          "JSBSim takes the scale lengths from the altitude: leave them null on --plant jsbsim")


def _rbf(scenario: Scenario, field: str, spec):
    try:
        return grid_net(spec.centres, spec.widths)
    except ValueError as err:
        raise _config_error(scenario, field, err) from None


def _build_baseline(scenario: Scenario, params, top, refs, thrust_tr, surf_tr):
    """The comparison controller of controller.baseline (betas from controller.gains unless given)."""
    from ptetc_fdm.control import baseline as B

    spec = scenario.controller
    bs = spec.baseline
    betas = {}
    for name in ("beta1", "beta2", "beta3", "beta4"):
        value = getattr(bs, name)
        betas[name] = getattr(spec.gains, name) if value is None else value
    try:
        gains = B.make_gains(scenario.n_uav, bs.k_v, bs.k_vi, bs.k_att, bs.k_rate, **betas)
    except ValueError as err:
        raise _config_error(scenario, "controller.baseline", err) from None
    try:
        return B.build_baseline(params, P.Graph(top.adjacency, top.leader), gains, refs,
                                scenario.dt_s, thrust_tr, surf_tr, filter_tau_s=bs.filter_tau_s,
                                cross_term=bs.cross_term, neighbour=spec.neighbour,
                                filter_init=spec.filter_init)
    except ValueError as err:
        raise _config_error(scenario, "controller.baseline", err) from None


LOG_HEADER = ("t_s", "uav") + OBS_NAMES + REF_COLUMNS + BAND_COLUMNS + HELD_COLUMNS + SIGNAL_NAMES


def log_columns(scenario: Scenario, actuated: bool) -> tuple[str, ...]:
    """log.csv's columns: LOG_HEADER, APPLIED_COLUMNS with actuators, then the columns of
    the sensors and the network that the scenario switches on (sim.effects)."""
    return LOG_HEADER + (APPLIED_COLUMNS if actuated else ()) + effect_columns(scenario)


def log_header(setup: Setup) -> tuple[str, ...]:
    """log.csv's columns for this run (:func:`log_columns`), then a user law's signals."""
    return log_columns(setup.scenario, setup.logs_applied) + law_columns(setup)


#: log.csv's last columns under a user law: one per name of its ``signal_names``.
LAW_SIGNAL_COLUMN = "law_<name>"
LAW_SIGNAL_DESCRIPTION = ("(the law's)", "with a user law only: its signal <name> (unit and meaning in meta.json's "
                          "law_signals; docs/controllers.md)")


def law_columns(setup: Setup) -> tuple[str, ...]:
    """The log.csv columns of a user law's signals, ``law_<name>`` (none for the built-in laws)."""
    runner = setup.controller
    return tuple("law_" + s for s in runner.signal_names) if isinstance(runner, LawRunner) else ()


#: Steps per block: what the recorder holds, and what is logged at a time while the run goes on.
LOG_BLOCK_STEPS = 2000


def event_columns(setup: Setup) -> tuple:
    """events.csv's columns: EVENT_COLUMNS, then the network's when its actuator links are on."""
    on = setup.effects is not None and setup.effects.actuators_on
    return EVENT_COLUMNS + (NETWORK_EVENT_COLUMNS if on else ())


def log_table(setup: Setup, rec: ArrayRecorder, every: int, start: int | None = None,
              stop: int | None = None):
    """Header and rows (one per logged step and UAV) of log.csv: every ``every``-th step
    (events.csv keeps every event whatever ``every`` is), of steps start..stop-1 (default:
    all the recorder holds, rec.start..rec.n-1)."""
    start = rec.start if start is None else start
    stop = rec.n if stop is None else stop
    first = -(-start // every) * every
    steps = slice(first, stop, every)
    rows = slice(first - rec.start, stop - rec.start, every)
    m, n = len(range(stop)[steps]), setup.scenario.n_uav
    header = log_columns(setup.scenario, rec.applied is not None) + law_columns(setup)
    out = np.empty((m, n, len(header)))                     # filled block by block, no temporaries
    r = sample_references(setup.scenario, setup.grid[steps])
    out[:, :, 0] = rec.t[rows][:, None]
    out[:, :, 1] = np.arange(1, n + 1)
    c = 2 + len(OBS_NAMES)
    out[:, :, 2:c] = rec.obs[rows]
    out[:, :, c] = r.V_d[:, None]
    out[:, :, c + 1] = r.V_d_dot[:, None]
    out[:, :, c + 2:c + 5] = r.att_d[:, None, :]
    c += 5
    for j in range(4):                                  # lo, hi per variable
        out[:, :, c + 2 * j] = rec.band_lo[rows, :, j]
        out[:, :, c + 2 * j + 1] = rec.band_hi[rows, :, j]
    c += 8
    out[:, :, c] = rec.thrust_held[rows]
    out[:, :, c + 1:c + 4] = rec.surf_held[rows]
    c += 4
    out[:, :, c:c + len(SIGNAL_NAMES)] = rec.signals[rows]
    c += len(SIGNAL_NAMES)
    if rec.applied is not None:
        out[:, :, c:c + 4] = rec.applied[rows]
        c += 4
    for name in ("meas", "sent", "law"):          # the effects' and the law's columns, in log_header's order
        if name in rec.extra:
            width = rec.extra[name].shape[2]
            out[:, :, c:c + width] = rec.extra[name][rows]
            c += width
    return header, out.reshape(m * n, len(header))


def events_bytes(rec: ArrayRecorder) -> bytes:
    """The lines of events.csv (no header) for the rows the recorder holds: one per event,
    time, UAV, channel and the value sent (blank for the other channel); in time order,
    then UAV, thrust before surfaces; values '%.10g' (compiled,
    :func:`ptetc_fdm.sim.record.format_events`; Python's own formatting if a value needs it)."""
    if "net_status" in rec.extra:
        return network_events_bytes(rec)
    n = rec.rows
    fired_t, fired_s = rec.fired_thrust[:n], rec.fired_surf[:n]
    n_events = int(fired_t.sum()) + int(fired_s.sum())
    buf = np.empty(n_events * 4 * (MAX_VALUE_BYTES + 1) + 64 * n_events + 64, dtype=np.uint8)
    used = format_events(np.ascontiguousarray(rec.t[:n]), np.ascontiguousarray(fired_t),
                         np.ascontiguousarray(fired_s), np.ascontiguousarray(rec.thrust_held[:n]),
                         np.ascontiguousarray(rec.surf_held[:n]), n, buf)
    return _events_bytes_python(rec) if used < 0 else buf[:used].tobytes()


def _events_bytes_python(rec: ArrayRecorder) -> bytes:
    """events_bytes by Python's own formatting (the reference; used for the values the
    compiled formatter leaves to Python)."""
    t_t, i_t, v_t = rec.events("thrust")
    t_d, i_d, v_d = rec.events("surfaces")
    rows = [(t, 0, i, f"{v:.10g},,,") for t, i, v in zip(t_t, i_t, v_t)]
    rows += [(t, 1, i, "," + ",".join(f"{x:.10g}" for x in v)) for t, i, v in zip(t_d, i_d, v_d)]
    rows.sort(key=lambda r: (r[0], r[2], r[1]))
    return "".join(f"{t:.10g},{i + 1},{('thrust', 'surfaces')[ch]},{vals}\n"
                   for t, ch, i, vals in rows).encode("latin1")


EVENTS_HEADER = (",".join(EVENT_COLUMNS) + "\n").encode("latin1")


def write_events(path: Path, rec: ArrayRecorder) -> None:
    """events.csv of the rows a recorder holds (a whole run's recorder: the run's)."""
    with open_for_writing(path) as f:
        f.write(EVENTS_HEADER + events_bytes(rec))


def kept_array(setup: Setup) -> np.ndarray:
    """The shared array (logged rows, KEPT_COLUMNS) a run keeps its log columns in."""
    return shared_array((kept_rows(setup.grid.shape[0], setup.scenario.log_every, setup.scenario.n_uav),
                         len(KEPT_COLUMNS)))


class _LogWriter:
    """The writer of a run's blocks (:mod:`ptetc_fdm.sim.blocks`): log.csv's rows, the
    columns the summary reads as log.csv gives them back (into ``kept``, shared with the
    run's process), and events.csv's lines."""

    def __init__(self, setup: Setup, out: Path, kept: np.ndarray | None = None):
        self.setup = setup
        header = log_header(setup)
        self.keep = [header.index(c) for c in KEPT_COLUMNS]
        self.kept = kept_array(setup) if kept is None else kept
        self.rows, self.events = 0, []
        self.log = open_for_writing(out / "log.csv")
        try:
            self.log.write((",".join(header) + "\n").encode("latin1"))
            self.events_file = open_for_writing(out / "events.csv")
            self.events_file.write((",".join(event_columns(setup)) + "\n").encode("latin1"))
        except BaseException:
            self.log.close()
            raise
        self.files = (self.log, self.events_file)

    def read(self, block: ArrayRecorder):
        """(log rows, events.csv bytes) of a block; its events (t as read back, UAV, channel) kept."""
        table = log_table(self.setup, block, self.setup.scenario.log_every)[1]
        fired = np.stack([block.fired_thrust, block.fired_surf], axis=2)
        k, i, ch = np.nonzero(fired)            # the order of events.csv
        self.events.append((read_back(block.t[k]), i + 1, ch))
        return table, events_bytes(block)

    def write(self, pending) -> None:
        table, events = pending
        kept = self.kept[self.rows:self.rows + len(table)]
        for chunk in format_table(table, (1,), threads=1, keep=self.keep, kept=kept):
            self.log.write(chunk)
        self.events_file.write(events)
        self.rows += len(table)

    def result(self) -> tuple:
        """(rows of log.csv, the events kept per block); both files closed."""
        try:
            self.log.close()
        finally:
            self.events_file.close()
        return self.rows, self.events


class _RunLogs:
    """log.csv and events.csv of a run, written block by block as the recorder hands its
    blocks over (by a forked child where the machine allows: sim/blocks.py), and the
    columns and events kept of them (``kept``: the array for the columns, :func:`kept_array`)."""

    def __init__(self, setup: Setup, out: Path, kept: np.ndarray | None = None):
        self.writer = _LogWriter(setup, out, kept)
        self.blocks = None

    def take(self, rec: ArrayRecorder, last: bool = False) -> None:
        """The rows the recorder holds, to be written (the run goes on); ``last``: no more
        follow (a run of one block is written here, not forked for)."""
        if self.blocks is None:
            self.blocks = ForkedBlocks(self.writer, rec) if not last and can_fork() else InlineBlocks(self.writer)
        self.blocks.put(rec)

    def close(self) -> Kept:
        """Finish both files; what the whole run kept (:func:`ptetc_fdm.sim.finish.run_data`
        makes the DataFrames)."""
        if self.blocks is None:
            self.blocks = InlineBlocks(self.writer)
        rows, events = self.blocks.close()
        events = tuple(np.concatenate(parts) for parts in zip(*events)) if events \
            else (np.empty(0), np.empty(0, np.int64), np.empty(0, np.int64))
        return Kept(self.writer.kept[:rows], events)


def fly_into(setup: Setup, plant, rec: ArrayRecorder, on_step=None):
    """The closed loop of ``setup`` on ``plant``, recorded into ``rec`` (no files; the
    inputs sampled block by block, ``setup.inputs``); ``on_step(k, ...)`` as for
    run_closed_loop. Raises SimulationStopped."""
    scen = setup.scenario
    sensors, links, broadcast = (None, None, None) if setup.effects is None \
        else setup.effects.make(setup.controller)
    if rec.applied is not None:
        on_step = _recording_applied(plant, rec, on_step)
    try:
        return run_closed_loop(plant, setup.controller, setup.thrust_trigger, setup.surface_trigger,
                               setup.grid, scen.initial_states(), None, None, recorder=rec,
                               on_step=on_step, stop_on_band_exit=scen.stop_on_band_exit,
                               inputs=setup.inputs, sensors=sensors, actuator_links=links,
                               broadcast=broadcast)
    except BaseException:
        if rec.applied is not None and rec.rows and plant.applied is not None:
            rec.applied[rec.rows - 1] = plant.applied       # the last step: stopped before on_step
        raise


def _recording_applied(plant, rec: ArrayRecorder, on_step):
    """on_step that first records the plant's actuator positions at step k (the plant has
    not stepped yet: they are those at t_k) into ``rec.applied``."""
    def step(k, *rest):
        rec.applied[k - rec.start] = plant.applied
        if on_step is not None:
            on_step(k, *rest)
    return step


def fly(setup: Setup, plant, out: Path, on_step=None, kept: np.ndarray | None = None):
    """The closed loop on ``plant`` with its logs, written while the run goes on: the
    recorder holds LOG_BLOCK_STEPS steps; each full block (and the last, however the run
    ends) is appended to log.csv and events.csv (by a forked child: sim/blocks.py).
    Returns (recorder, the SimulationStopped or None); the recorder holds the last block,
    ``recorder.n`` is the steps done and ``recorder.kept`` what the run kept (:class:`Kept`;
    its columns in ``kept`` when given, :func:`kept_array`). ``on_step(k)`` is called after
    every step k."""
    scen = setup.scenario
    out = Path(out)
    logs = _RunLogs(setup, out, kept)
    rec = ArrayRecorder(min(LOG_BLOCK_STEPS, setup.grid.shape[0]), scen.n_uav, on_full=logs.take,
                        applied=setup.logs_applied)
    step_done = None if on_step is None else (lambda k, *_: on_step(k))
    stop = None
    try:
        fly_into(setup, plant, rec, step_done)
    except SimulationStopped as exc:
        stop = exc
    except KeyboardInterrupt:
        stop = SimulationStopped(f"interrupted at t = {setup.grid[rec.n - 1]:.3f} s" if rec.n else "interrupted")
    finally:
        try:
            logs.take(rec, last=True)
        finally:
            rec.kept = logs.close()
    return rec, stop


#: wind.csv of a run under wind: the wind series columns, then airspeed and ground speed.
WIND_COLUMNS = SERIES_COLUMNS + ("V_air_mps", "V_ground_mps")
WIND_DESCRIPTIONS = {**SERIES_DESCRIPTIONS,
                     "t_s": ("s", "time of the state (the wind the aerodynamics used there)"),
                     "V_air_mps": ("m/s", "airspeed |v - R1^T w| (= V_mps of log.csv: the law's V)"),
                     "V_ground_mps": ("m/s", "ground speed |v|")}


def write_wind(path: Path, record: list, grid: np.ndarray, every: int) -> None:
    """wind.csv: per logged step k (every ``every``-th, as log.csv) and UAV the plant's
    wind_record row of the state at t_k."""
    steps = min(len(record), grid.shape[0])
    k = np.arange(0, steps, every)
    rec = np.stack([record[i] for i in k])                    # (K, N, 8)
    n = rec.shape[1]
    table = np.column_stack((np.repeat(grid[k], n), np.tile(np.arange(1, n + 1), k.size),
                             rec.reshape(-1, rec.shape[2])))
    write_table_csv(path, WIND_COLUMNS, table, int_columns=(1,))


def default_out(setup: Setup, root: Path = Path("runs")) -> Path:
    """runs/<name>-<plant>-<trigger>[-<law>] (no suffix for the prescribed-time law), the
    scenario name made safe for a path
    (one component: letters, digits, '.', '_', '-'; no leading dot)."""
    name = re.sub(r"[^A-Za-z0-9._-]+", "_", setup.scenario.name).lstrip(".")[:100] or "run"
    law = setup.scenario.controller.law
    return Path(root) / (f"{name}-{setup.plant_kind}-{setup.thrust_trigger.name}"
                         + ("" if law == "ptetc" else f"-{L.short_name(law)}"))


def run(setup: Setup, out: Path, progress: bool = False, force: bool = False) -> dict:
    """Fly the closed loop and write the run directory ``out`` (docs/runs.md).

    The files go into a fresh sibling ``.<name>.partial-<pid>``, renamed to ``out`` when
    the run ends, however it ends; meta.json says how (``status``, ``stop_reason``).
    SIGINT and SIGTERM end the run between two steps and keep its logs.

    Raises
    ------
    ConfigError
        Before anything is written: ``out`` is in use (not empty: ``force`` replaces a
        run directory, never anything else), locked by another run, or not writable.
    SimulationStopped
        After writing: the run stopped part-way (RunInterrupted for a signal).
    OSError
        Writing failed part-way (filename: the path under ``out``); what was written is kept.
    """
    scen = setup.scenario
    signals = StopSignals()
    rows = kept_rows(setup.grid.shape[0], scen.log_every, scen.n_uav)
    with signals, RunDirectory(out, force) as rd, started(rows) as finisher:
        kept = finisher.columns
        plant = make_plant(setup.plant_kind, setup.params, scen.n_uav, scen.dt_s,
                           setup.environment, scen.aircraft, setup.actuators,
                           scen.wind_spec(), scen.n_steps)
        bar, tick = _progress(setup.grid.shape[0]) if progress else (None, None)

        def on_step(k):
            signals.check()
            if tick is not None:
                tick(k)

        try:
            rd.start()
            rec, stop = fly(setup, plant, rd.path, on_step, kept)
            record = getattr(plant, "wind_record", None)     # (a plant outside plants/ may have none)
            if record is not None:
                write_wind(rd.path / "wind.csv", record, setup.grid, scen.log_every)
            if signals.raised:
                t = f" at t = {setup.grid[rec.n - 1]:.3f} s" if rec.n else ""
                stop = RunInterrupted(signals.signum, f"interrupted by {signals.name}{t}")
        except BaseException as exc:
            if rd.path is not None:
                _write_meta(rd.path, _meta(setup, exc), quiet=True)
            if isinstance(exc, OSError):
                raise _named(exc, rd) from None
            raise
        finally:
            plant.close()
            if bar is not None:
                bar.close()
        try:
            _write_meta(rd.path, _meta(setup, stop))
            # from memory (log.csv is not read back), by the child that imported what it takes
            summary = finisher.finish(rd.path, rec.kept.columns.shape[0], rec.kept.events,
                                      scen.analysis.figures)
        except OSError as exc:      # the logs are complete, the rest is not: meta.json says so
            _write_meta(rd.path, _meta(setup, exc), quiet=True)
            raise _named(exc, rd) from None
    if stop is None and signals.signum is not None:
        stop = RunInterrupted(signals.signum, f"{signals.name} received as the run ended "
                                               "(the run directory is complete)")
    if stop is not None:
        raise stop
    return summary


def _named(exc: OSError, rd: RunDirectory) -> OSError:
    """The OSError naming its path under the final directory."""
    return OSError(exc.errno, exc.strerror or str(exc), str(rd.shown_path(exc.filename)))


def _write_meta(run_path: Path, meta: dict, quiet: bool = False) -> None:
    """meta.json, not through a symlink; a failed write leaves no meta.json (the directory
    then reads as incomplete). ``quiet``: a failure is not raised (another error is)."""
    path = run_path / "meta.json"
    try:
        with open_for_writing(path, "w") as f:
            f.write(json.dumps(meta, indent=2) + "\n")
    except OSError:
        path.unlink(missing_ok=True)
        if not quiet:
            raise


def _status(stop) -> tuple[str, str | None]:
    """(status, stop_reason) of meta.json for how the run ended."""
    if stop is None:
        return "completed", None
    if isinstance(stop, (RunInterrupted, KeyboardInterrupt)):
        return "interrupted", str(stop) or "interrupted"
    if isinstance(stop, SimulationStopped):
        return "stopped", str(stop)
    return "failed", f"{type(stop).__name__}: {stop}"


def _meta(setup: Setup, stop) -> dict:
    """meta.json: the run's settings and how it ended (``status``: completed, stopped
    (band exit, non-finite value), interrupted (SIGINT, SIGTERM) or failed (an error))."""
    scen = setup.scenario
    status, reason = _status(stop)
    return {
        "scenario": scen.name,
        "source": scen.source,
        "plant": setup.plant_kind,
        "environment": setup.environment if setup.plant_kind == "jsbsim" else "analytic",
        "trigger": setup.thrust_trigger.name,
        "controller": scen.controller.law,
        "law_params": law_params(setup),
        "law_signals": law_signals(setup),
        "dt_s": scen.dt_s,
        "duration_s": scen.duration_s,
        "log_every": scen.log_every,
        "completed": status == "completed",
        "status": status,
        "stop_reason": reason,
        "prescribed_time_s": scen.controller.constants.Tc_s,
        "settle_bands": {"m/s": scen.analysis.settle_speed_mps, "deg": scen.analysis.settle_angle_deg},
        "neighbour_loop_gain": setup.controller.loop_gain,
        "command_limits": plausible_limits(scen.aircraft, setup.actuators),
        "provenance": provenance(),
    }


def law_params(setup: Setup) -> dict:
    """The user law's validated params as JSON values ({} for the built-in laws)."""
    runner = setup.controller
    if not isinstance(runner, LawRunner) or runner.name in L.BUILTIN:
        return {}
    params = runner.law.setup.params
    return params.model_dump(mode="json") if hasattr(params, "model_dump") else json.loads(
        json.dumps(params, default=str))


def law_signals(setup: Setup) -> dict:
    """{log column: [unit, meaning]} of a user law's signals ({} for the built-in laws)."""
    runner = setup.controller
    if not isinstance(runner, LawRunner) or runner.name in L.BUILTIN:
        return {}
    desc = runner.law.signal_descriptions
    return {"law_" + s: list(desc.get(s, (s.rsplit("_", 1)[-1], "signal of the law")))
            for s in runner.signal_names}


def _progress(total: int):
    """A tqdm bar on a terminal (none otherwise), updated every 1000 steps."""
    import sys

    from tqdm import tqdm

    if not sys.stderr.isatty():
        return None, None
    tqdm.monitor_interval = 0           # (no monitor thread: the log writer and the figures fork)
    bar = tqdm(total=total, unit="step", unit_scale=True, mininterval=0.5)

    def on_step(k):
        if k % 1000 == 999:
            bar.update(1000)
    return bar, on_step
