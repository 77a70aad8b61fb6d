"""Scenario files: YAML -> a validated, immutable Scenario.

Every error is a ConfigError naming the file, the field and what is wrong.
Angles are written in degrees in the file and held in radians here.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ptetc_fdm.aircraft.params import find_aircraft
from ptetc_fdm.errors import ConfigError

DEG = math.pi / 180.0


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False)


def _check_spec(builder, spec, *args):
    """Build once to validate user data; re-raise the module's error as a ValueError reason."""
    try:
        builder(spec, *args)
    except ValueError as err:
        raise ValueError(getattr(err, "reason", str(err))) from None
    return spec


class StateBands(_Strict):
    """Constraint bands of one UAV's states: {abs: f} or {lower: f, upper: f}, each f a
    number or an expression in t (speed in m/s, angles in degrees)."""

    speed_mps: dict = {"lower": 0.0, "upper": 100.0}
    roll_deg: dict = {"abs": 90.0}
    pitch_deg: dict = {"abs": 90.0}
    yaw_deg: dict = {"abs": 180.0}

    @field_validator("speed_mps", "roll_deg", "pitch_deg", "yaw_deg")
    @classmethod
    def _band(cls, spec, info):
        from ptetc_fdm.scenario.bands import Band
        return _check_spec(Band.from_spec, spec, info.field_name)

    def bands(self):
        """Band objects (V, roll, pitch, yaw) in SI."""
        from ptetc_fdm.scenario.bands import Band
        return (Band.from_spec(self.speed_mps, "speed_mps"),
                Band.from_spec(self.roll_deg, "roll_deg", DEG),
                Band.from_spec(self.pitch_deg, "pitch_deg", DEG),
                Band.from_spec(self.yaw_deg, "yaw_deg", DEG))


class InitialState(_Strict):
    """One UAV: initial state (Table 2; position NED: x north, y east; altitude up) and bands."""

    x_m: float = 0.0
    y_m: float = 0.0
    altitude_m: float = 100.0
    V_mps: float = Field(gt=0.0, description="airspeed; must be > 0")
    alpha_deg: float = 0.0
    beta_deg: float = 0.0
    phi_deg: float = 0.0
    theta_deg: float = 0.0
    psi_deg: float = 0.0
    p_degps: float = 0.0
    q_degps: float = 0.0
    r_degps: float = 0.0
    bands: StateBands = StateBands()

    def state(self) -> np.ndarray:
        """The 12-state vector of ptetc_fdm.aircraft.model (SI, rad)."""
        a, b = self.alpha_deg * DEG, self.beta_deg * DEG
        u = self.V_mps * math.cos(a) * math.cos(b)
        v = self.V_mps * math.sin(b)
        w = self.V_mps * math.sin(a) * math.cos(b)
        return np.array([
            self.x_m, self.y_m, -self.altitude_m, u, v, w,
            self.phi_deg * DEG, self.theta_deg * DEG, self.psi_deg * DEG,
            self.p_degps * DEG, self.q_degps * DEG, self.r_degps * DEG,
        ])


class Step(_Strict):
    t_s: float = Field(ge=0.0)
    amplitude: float


class Doublet(_Strict):
    t_s: float = Field(ge=0.0)
    width_s: float = Field(gt=0.0, description="duration of each half")
    amplitude: float


class InputChannel(_Strict):
    """A constant plus steps and doublets, in the channel's unit (N or deg)."""

    trim: float = 0.0
    steps: tuple[Step, ...] = ()
    doublets: tuple[Doublet, ...] = ()


class OpenLoop(_Strict):
    """Open-loop input profile, the same for every UAV.

    ``ramp_s`` is the rise time of every step edge (a raised-cosine ramp);
    0 gives ideal steps.
    """

    ramp_s: float = Field(default=0.0, ge=0.0)
    thrust_N: InputChannel = InputChannel()
    aileron_deg: InputChannel = InputChannel()
    elevator_deg: InputChannel = InputChannel()
    rudder_deg: InputChannel = InputChannel()


class CrossCheck(_Strict):
    """Tolerances of the cross-check: NESC delta% per state, default for all."""

    tolerance_pct: float = Field(default=0.1, gt=0.0)
    per_state_pct: dict[str, float] = {}


class Reference(_Strict):
    """The leader's commands: speed (m/s) and attitude (deg), each a number, an
    expression in t or a first-order lag {initial, segments: [[t_s, target, tau_s], ...]}."""

    speed_mps: Any = 20.0
    attitude_deg: dict[Literal["roll", "pitch", "yaw"], Any] = {}

    @field_validator("speed_mps")
    @classmethod
    def _speed(cls, spec):
        from ptetc_fdm.scenario.references import signal
        return _check_spec(signal, spec, "speed_mps")

    @field_validator("attitude_deg")
    @classmethod
    def _attitude(cls, spec):
        from ptetc_fdm.scenario.references import AttitudeReference
        return _check_spec(lambda s: AttitudeReference(**s), spec)


class Disturbance(_Strict):
    """d_v (m/s^2) and d_w (rad/s^2) of eq. (1), body axes: three components for all
    UAVs, {uav: [3]} by UAV number, or one row per UAV (see environment.py)."""

    d_v_mps2: Any = None
    d_w_radps2: Any = None


class TriggerChannel(_Strict):
    a_rel: float = Field(default=0.5, gt=0.0, lt=1.0, description="relative threshold")
    a_abs: float = Field(default=1.0, gt=0.0, description="absolute threshold (N; deg for surfaces)")


class Triggers(_Strict):
    """Which rule decides when commands are sent (the same for both channels), and its thresholds."""

    kind: Literal["periodic", "fixed", "relative"] = "relative"
    thrust_N: TriggerChannel = TriggerChannel(a_rel=0.6, a_abs=1.0)
    surfaces_deg: TriggerChannel = TriggerChannel(a_rel=0.5, a_abs=1.0)


class LawConstantsSpec(_Strict):
    """Team-wide constants of the law: 0 < mu < 1, Tc and Tf in s, varsigma, iota > 0."""

    mu: float = Field(gt=0.0, lt=1.0)
    Tc_s: float = Field(gt=0.0)
    Tf_s: float = Field(gt=0.0)
    varsigma: float = Field(gt=0.0)
    iota: float = Field(gt=0.0)


class GainSwitch(_Strict):
    """From t > t_s on, gain ``gain`` of UAV ``uav`` (1-based) takes ``value``."""

    t_s: float = Field(ge=0.0)
    uav: int = Field(ge=1)
    gain: str
    value: float | list[float]


class RBFSpec(_Strict):
    """Gaussian RBF network: centres on the grid of the per-input axes, one width per input."""

    centres: list[list[float]]
    widths: list[float]


class BaselineSpec(_Strict):
    """The comparison controller (``law: baseline``; docs/analysis.md): command-filtered
    backstepping with linear gains. Each gain is a number (all UAVs) or one per UAV;
    k_att and k_rate may also be per axis ([roll, pitch, yaw] / [p, q, r], or per UAV
    [[a, b, c], ...]). beta1..beta4 default to the prescribed-time law's (controller.gains).
    ``sampling: periodic`` sends every step whatever triggers.kind says (the comparison
    controller of the paper's Fig. 3 is sampled); ``scenario`` uses the scenario's rule."""

    k_v: float | list[float] = Field(default=2.0, description="speed loop, 1/s")
    k_vi: float | list[float] = Field(default=0.0, description="speed integral, 1/s^2 (0: none)")
    k_att: float | list[float] | list[list[float]] = Field(default=5.0, description="attitude loop, 1/s")
    k_rate: float | list[float] | list[list[float]] = Field(default=25.0, description="rate loop, 1/s")
    filter_tau_s: float = Field(default=0.01, gt=0.0, description="first-order command filter")
    cross_term: bool = True
    sampling: Literal["periodic", "scenario"] = "periodic"
    beta1: float | list[float] | None = None
    beta2: float | list[float] | None = None
    beta3: float | list[float] | None = None
    beta4: float | list[float] | None = None


class ControllerSpec(_Strict):
    """The law and its options (docs/controller.md section 9 says what each does).

    ``law: ptetc`` is the prescribed-time law; ``law: baseline`` the comparison
    controller of the ``baseline`` block (the ptetc fields stay required: the
    baseline takes its consensus weights from them unless given, and Tc_s is the
    instant after which both are scored)."""

    law: Literal["ptetc", "baseline"] = "ptetc"
    baseline: BaselineSpec = BaselineSpec()
    surface_law: Literal["certainty_equivalence", "paper"] = "certainty_equivalence"
    neighbour: Literal["model", "finite_difference", "none"] = "model"
    band_mapping: Literal["network", "agent"] = "network"
    filter_init: Literal["rate", "virtual"] = "rate"
    cross_term: bool = True
    gain_cap: float = Field(ge=0.0)
    check_loop_gain: bool = True
    initial_lambda_v: float = 0.0
    initial_lambda_w: float = 0.0
    initial_g_hat: float = 0.0
    constants: LawConstantsSpec
    gains: dict[str, float | list[float] | list[list[float]]]
    switches: tuple[GainSwitch, ...] = ()
    rbf_speed: RBFSpec
    rbf_rate: RBFSpec


class Analysis(_Strict):
    """Bands the tracking errors x_i - x_d must settle into (the summary's settling times)."""

    settle_speed_mps: float = Field(default=0.5, gt=0.0)
    settle_angle_deg: float = Field(default=0.5, gt=0.0)


class Scenario(_Strict):
    """A scenario file, validated and immutable (:func:`load`); SI units inside except
    where a field's name says otherwise (``_deg``). :meth:`with_changes` makes changed copies."""

    name: str
    description: str = ""
    aircraft: str = "ptetc_uav"
    rate_convention: Literal["per_rad_s", "nondimensional"] | None = None
    plant: Literal["analytic", "jsbsim"] = "analytic"
    environment: Literal["matched", "standard"] = "matched"
    dt_s: float = Field(gt=0.0)
    duration_s: float = Field(gt=0.0)
    seed: int = 0
    log_every: int = Field(default=1, ge=1, description="log every k-th step")
    uavs: tuple[InitialState, ...] = Field(min_length=1)
    open_loop: OpenLoop | None = None
    crosscheck: CrossCheck = CrossCheck()
    reference: Reference = Reference()
    topology: dict[str, Any] | None = None
    disturbances: Disturbance = Disturbance()
    triggers: Triggers = Triggers()
    controller: ControllerSpec | None = None
    analysis: Analysis = Analysis()
    stop_on_band_exit: bool = True

    #: Set by load(): where the file came from (for error messages).
    source: str = Field(default="<memory>", exclude=True)

    @field_validator("aircraft")
    @classmethod
    def _aircraft_exists(cls, name: str) -> str:
        try:
            find_aircraft(name)
        except ConfigError as err:
            raise ValueError(err.reason if err.field else str(err)) from None
        return name

    @model_validator(mode="after")
    def _steps_fit(self):
        if self.dt_s > self.duration_s:
            raise ValueError("dt_s must not exceed duration_s")
        return self

    @field_validator("topology")
    @classmethod
    def _topology(cls, spec):
        from ptetc_fdm.scenario.topology import Topology
        return None if spec is None else _check_spec(Topology.from_data, spec)

    def graph(self):
        """The communication graph (the project default when the file gives none)."""
        from ptetc_fdm.scenario.topology import Topology, paper_default
        if self.topology is None:
            if self.n_uav != 3:
                raise ConfigError(self.source, "topology", f"required for {self.n_uav} UAVs (the default is for 3)")
            return paper_default()
        try:
            return Topology.from_data(self.topology, self.n_uav)
        except ValueError as err:
            raise ConfigError(self.source, "topology" + (f".{err.field}" if getattr(err, "field", "") else ""),
                              getattr(err, "reason", str(err))) from None

    def disturbance_model(self):
        """The disturbances d_v, d_w of the ``disturbances`` section (world.disturbances)."""
        from ptetc_fdm.world.disturbances import Disturbances
        try:
            return Disturbances.from_data(self.disturbances.d_v_mps2, self.disturbances.d_w_radps2, self.n_uav)
        except ValueError as err:
            raise ConfigError(self.source, "disturbances" + (f".{err.field}" if getattr(err, "field", "") else ""),
                              getattr(err, "reason", str(err))) from None

    @property
    def n_uav(self) -> int:
        return len(self.uavs)

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.dt_s))

    def time_grid(self) -> np.ndarray:
        """t_k = k dt for k = 0..n_steps."""
        return np.arange(self.n_steps + 1) * self.dt_s

    def initial_states(self) -> np.ndarray:
        """(N, 12) initial states in SI."""
        return np.stack([u.state() for u in self.uavs])

    def with_changes(self, changes: dict | None = None, /, **fields) -> "Scenario":
        """A copy with some fields changed, validated again as a file would be.

        Parameters
        ----------
        changes : dict, optional
            {path: value}, a path being the keys from the top of the YAML structure
            joined by dots; list items by their 0-based index: ``"dt_s"``,
            ``"triggers.thrust_N.a_rel"``, ``"uavs.1.V_mps"`` (or ``"uavs[1].V_mps"``).
            A mapping missing on the way (a section left out) is created.
        **fields
            Top-level fields replaced whole: ``controller={...}``.

        Returns
        -------
        Scenario
            The changed copy (same ``source``).

        Raises
        ------
        ConfigError
            Naming the path that does not exist or the field whose value is invalid.
        """
        data = self.model_dump()
        data.update(fields)
        for path, value in (changes or {}).items():
            _set_path(data, str(path), value, self.source)
        return _validate(data, self.source)


def _set_path(data: dict, path: str, value, source: str) -> None:
    """data[k1][k2]... = value for the dotted ``path`` (ConfigError if it cannot exist)."""
    keys = path.replace("[", ".").replace("]", "").split(".")
    if not all(keys):
        raise ConfigError(source, path, "not a dotted path (keys joined by '.')")
    node = data
    for depth, key in enumerate(keys):
        here = ".".join(keys[:depth])
        if isinstance(node, dict):
            if key not in node and key.isdigit() and int(key) in node:
                key = int(key)                  # mappings keyed by UAV number
            if depth == len(keys) - 1:
                node[key] = value
            elif node.get(key) is None:
                node[key] = {}
            elif isinstance(node[key], tuple):
                node[key] = list(node[key])
        elif isinstance(node, list):
            if not (key.isdigit() and int(key) < len(node)):
                raise ConfigError(source, path, f"{here} has items 0..{len(node) - 1}, not {key!r}")
            key = int(key)
            if depth == len(keys) - 1:
                node[key] = value
            elif isinstance(node[key], tuple):
                node[key] = list(node[key])
        else:
            raise ConfigError(source, path, f"{here} is a value ({node!r}), not a mapping or list")
        node = node[key] if depth < len(keys) - 1 else None


def load(path: str | Path) -> Scenario:
    """Read and validate a scenario file; raises ConfigError on any problem."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(path, "", "scenario file not found")
    try:
        raw = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or "invalid YAML"
        raise ConfigError(path, "", f"YAML syntax error{where}: {problem}") from None
    if not isinstance(raw, dict):
        raise ConfigError(path, "", "expected a mapping of scenario fields at the top level")
    return _validate(raw, str(path))


def _validate(raw: dict, source: str) -> Scenario:
    try:
        scenario = Scenario.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise ConfigError(source, _field_path(err["loc"]), _reason(err)) from None
    return scenario.model_copy(update={"source": source})


def _field_path(loc: tuple) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif item in ("function-after", "function-before") or "[" in str(item):
            continue
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(top level)"


def _reason(err: dict) -> str:
    kind = err["type"]
    if kind == "extra_forbidden":
        return "unknown key"
    if kind == "missing":
        return "required field is missing"
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if "input" in err and not isinstance(err["input"], (dict, list, tuple)):
        shown = repr(err["input"])
        return f"{msg} (got {shown[:60]})"
    return msg
