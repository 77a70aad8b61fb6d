"""Scenario files: YAML -> a validated, immutable Scenario.

Every error is a ConfigError naming the file, the field and what is wrong.
Angles are written in degrees in the file and held in radians here.
"""

from __future__ import annotations

import difflib
import math
import re
import typing
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (AfterValidator, BaseModel, BeforeValidator, ConfigDict, Field, Strict, ValidationError,
                      field_validator, model_validator)
from pydantic.json_schema import SkipJsonSchema

from ptetc_fdm.aircraft.params import find_aircraft
from ptetc_fdm.scenario.actuators import ActuatorChanges
from ptetc_fdm.scenario.command_filter import CommandFilterSpec
from ptetc_fdm.scenario.mismatch import Mismatch
from ptetc_fdm.errors import ConfigError, raise_all
from ptetc_fdm.yamlfile import MAX_MAGNITUDE, bad_numbers, read_mapping

DEG = math.pi / 180.0
#: A run of more steps (duration_s / dt_s) is refused: a guard against overflowing step
#: counts (1 / 1e-300), far above what memory allows (that is estimated before a run).
MAX_STEPS = 1_000_000_000

#: A scenario name: it becomes part of run directory names, so nothing a path could misread.
_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]{0,99}")

def _number(value):
    """A boolean is not a number (YAML's true would be 1.0); a string is one if it reads as a
    number ('0.4' from a notebook or --set)."""
    if isinstance(value, bool):
        raise ValueError(f"expected a number, got the boolean {str(value).lower()} (booleans are not numbers)")
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            raise ValueError("Input should be a valid number") from None
    return value


def _bounded(value: float) -> float:
    """Finite and at most MAX_MAGNITUDE: a number that overflows in products is refused."""
    if not abs(value) <= MAX_MAGNITUDE:
        raise ValueError(f"not a finite number of magnitude at most {MAX_MAGNITUDE:g} (got {value:g})")
    return value


Real = Annotated[float, BeforeValidator(_number), AfterValidator(_bounded)]
# Counts are integers: 2.0, '2' and true are refused.
Count = Annotated[int, Strict()]
Flag = Annotated[bool, Strict()]
#: A gain: one number for all UAVs, one per UAV, or per UAV and axis.
GainValue = Real | list[Real] | list[list[Real]]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False, allow_inf_nan=False)


def _check_spec(builder, spec, *args):
    """Build once to validate user data; re-raise the module's error as a ValueError reason."""
    try:
        builder(spec, *args)
    except ValueError as err:
        raise ValueError(getattr(err, "reason", str(err))) from None
    return spec


_BAND_HELP = ("{abs: f} for -f(t) < x < f(t), or {lower: f_l, upper: f_u}; each f a number, an "
              "expression in t (s) or a lag {initial, segments}")


from ptetc_fdm.scenario.wind import Wind  # noqa: E402  (it uses the field types above)


class StateBands(_Strict):
    """Constraint bands of one UAV's true states (the run stops when a state leaves its band,
    unless stop_on_band_exit is false). Each band: {abs: f} for -f(t) < x < f(t), or
    {lower: f_l, upper: f_u}; each f a number, an expression in t or a lag (see reference)."""

    speed_mps: dict = Field(default={"lower": 0.0, "upper": 100.0},
                            description="airspeed band, m/s. " + _BAND_HELP,
                            examples=[{"lower": 0.0, "upper": 100.0}])
    roll_deg: dict = Field(default={"abs": 90.0}, description="roll band, deg. " + _BAND_HELP,
                           examples=[{"abs": 5.0}])
    pitch_deg: dict = Field(default={"abs": 90.0}, description="pitch band, deg. " + _BAND_HELP,
                            examples=[{"abs": "5 + sin(0.1*t)"}])
    yaw_deg: dict = Field(default={"abs": 180.0}, description="yaw band, deg. " + _BAND_HELP,
                          examples=[{"abs": "5*exp(-t) + 5"}])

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

    x_m: Real = Field(default=0.0, description="north position, m")
    y_m: Real = Field(default=0.0, description="east position, m")
    altitude_m: Real = Field(default=100.0, description="altitude above the origin, m")
    V_mps: Real = Field(gt=0.0, description="airspeed, m/s (> 0)", examples=[20.0])
    alpha_deg: Real = Field(default=0.0, description="angle of attack, deg")
    beta_deg: Real = Field(default=0.0, description="sideslip angle, deg")
    phi_deg: Real = Field(default=0.0, description="roll angle, deg")
    theta_deg: Real = Field(default=0.0, description="pitch angle, deg")
    psi_deg: Real = Field(default=0.0, description="yaw (heading) angle, deg")
    p_degps: Real = Field(default=0.0, description="body roll rate, deg/s")
    q_degps: Real = Field(default=0.0, description="body pitch rate, deg/s")
    r_degps: Real = Field(default=0.0, description="body yaw rate, deg/s")
    bands: StateBands = Field(default=StateBands(), description="constraint bands of this UAV's states")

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
    """A step of ``amplitude`` from t_s on."""

    t_s: Real = Field(ge=0.0, description="time of the step, s")
    amplitude: Real = Field(description="size of the step, in the channel's unit (N or deg)")


class Doublet(_Strict):
    """+amplitude for width_s from t_s, then -amplitude for width_s, then 0."""

    t_s: Real = Field(ge=0.0, description="start, s")
    width_s: Real = Field(gt=0.0, description="duration of each half, s")
    amplitude: Real = Field(description="size, in the channel's unit (N or deg)")


class InputChannel(_Strict):
    """A constant plus steps and doublets, in the channel's unit (N or deg)."""

    trim: Real = Field(default=0.0, description="constant part, in the channel's unit (N or deg)")
    steps: tuple[Step, ...] = Field(default=(), description="steps added to the trim")
    doublets: tuple[Doublet, ...] = Field(default=(), description="doublets added to the trim")


class OpenLoop(_Strict):
    """Open-loop input profile of `ptetc crosscheck`, the same for every UAV."""

    ramp_s: Real = Field(default=0.0, ge=0.0,
                         description="rise time of every step edge (raised cosine), s; 0: ideal steps")
    thrust_N: InputChannel = Field(default=InputChannel(), description="thrust, N")
    aileron_deg: InputChannel = Field(default=InputChannel(), description="aileron deflection, deg")
    elevator_deg: InputChannel = Field(default=InputChannel(), description="elevator deflection, deg")
    rudder_deg: InputChannel = Field(default=InputChannel(), description="rudder deflection, deg")


class CrossCheck(_Strict):
    """Tolerances of the cross-check (NESC delta% per state)."""

    tolerance_pct: Real = Field(default=0.1, gt=0.0, description="largest delta% of every state, %")
    per_state_pct: dict[str, Real] = Field(default={}, description="per-state tolerances (state name: %), "
                                           "overriding tolerance_pct", examples=[{"psi_rad": 0.5}])
    analytic_integrator: Literal["rk4", "jsbsim"] = Field(
        default="rk4", description="the analytic plant's integration: rk4 (RK4 at dt, the paper's), or jsbsim "
        "(the matched JSBSim plant's Adams-Bashforth frames and restart ladder, fed JSBSim's wind of every "
        "frame; for turbulence, docs/wind.md)")


class Reference(_Strict):
    """The leader's commands. Each is a number, an expression in t (s) such as
    "40 - 20*exp(-t)", or a first-order lag {initial: x0, segments: [[t_start_s, target, tau_s], ...]}."""

    speed_mps: Any = Field(default=20.0, description="commanded airspeed V_d(t), m/s",
                           examples=[{"initial": 20.0, "segments": [[0.0, 40.0, 1.0]]}])
    attitude_deg: dict[Literal["roll", "pitch", "yaw"], Any] = Field(
        default={}, description="commanded attitude (roll, pitch, yaw), deg; an axis not given is 0",
        examples=[{"roll": 0.0, "pitch": 0.0, "yaw": "2*sin(0.5*t)"}])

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
    """The disturbances of eq. (1), body axes. Each: three components [x, y, z] (numbers or
    expressions in t) for every UAV, {uav: [3]} by UAV number (others zero), or one entry per
    UAV (three components or null)."""

    d_v_mps2: Any = Field(default=None, description="acceleration disturbance d_v, m/s^2; null: none",
                          examples=[["0.25*sin(t)", "0.4*cos(2*t)", "0.3*cos(t)"]])
    d_w_radps2: Any = Field(default=None, description="angular acceleration disturbance d_w, rad/s^2; "
                            "null: none", examples=[{2: ["0.3*cos(2*t)", "0.5*sin(2*t)", "0.25*sin(t)"]}])


class TriggerChannel(_Strict):
    """Thresholds of one channel's rule: relative sends when |command - held| >= a_rel |held| + a_abs,
    fixed when >= a_abs (the paper's eqs. 30-31, 57-58)."""

    a_rel: Real = Field(default=0.5, gt=0.0, lt=1.0, description="relative threshold (paper: a1, a3), 1")
    a_abs: Real = Field(default=1.0, gt=0.0, description="absolute threshold (paper: a2, a4), N for thrust, "
                        "deg for the surfaces")


class Triggers(_Strict):
    """Which rule decides when commands are sent (the same for both channels), and its thresholds."""

    kind: Literal["periodic", "fixed", "relative"] = Field(
        default="relative", description="periodic: every step; fixed: the paper's static rule (a_abs); "
        "relative: the paper's rule (a_rel, a_abs)")
    thrust_N: TriggerChannel = Field(default=TriggerChannel(a_rel=0.6, a_abs=1.0),
                                     description="thrust thresholds (paper: a1 = 0.6, a2 = 1 N)")
    surfaces_deg: TriggerChannel = Field(default=TriggerChannel(a_rel=0.5, a_abs=1.0),
                                         description="surface thresholds (paper: a3 = 0.5, a4 = 1 deg)")


class LawConstantsSpec(_Strict):
    """Team-wide constants of the law (defaults: the paper's, Tf_s the project's, docs/controller.md)."""

    mu: Real = Field(default=0.13, gt=0.0, lt=1.0, description="exponent of the prescribed-time feedback, 1 "
                     "(paper: 0.13)")
    Tc_s: Real = Field(default=3.0, gt=0.0, description="prescribed convergence time Tc, s (paper: 3)")
    Tf_s: Real = Field(default=0.3, gt=0.0, description="command filter time Tf, s (paper: 1; 0.3 keeps the "
                       "relative surface trigger from oscillating, docs/controller.md 7a)")
    varsigma: Real = Field(default=0.1, gt=0.0, description="width of the compensation term tanh(Phi/varsigma), "
                           "1 (paper: 0.1)")
    iota: Real = Field(default=0.1, gt=0.0, description="regulariser of the paper's surface law (60), 1 "
                       "(not given; used by surface_law: paper only)")


class GainsSpec(_Strict):
    """Gains of the law (names as in the paper, Section 4). Each is one number for all UAVs or a
    list of one number per UAV; k21 k22 k31 k32 gamma_w chi_w1 are diagonal matrices: a number
    (k I), [a, b, c] (the same diagonal for all UAVs) or one [k] or [a, b, c] per UAV.
    Defaults: the paper's gains of UAV 1 for every UAV; beta1..beta4 the project's choice
    (docs/controller.md 6)."""

    beta1: GainValue = Field(default=1.0, description="leader weight of the speed consensus error (23), 1 "
                             "(not given)")
    beta2: GainValue = Field(default=0.05, description="neighbour weight of the speed consensus error (23), 1 "
                             "(not given; keeps the neighbour loop gain < 1)")
    beta3: GainValue = Field(default=1.0, description="leader weight of the attitude consensus error (28), 1 "
                             "(not given)")
    beta4: GainValue = Field(default=0.05, description="neighbour weight of the attitude consensus error (28), 1 "
                             "(not given)")
    k11: GainValue = Field(default=20.0, description="speed law gain (34), 1 (paper: 20)")
    k12: GainValue = Field(default=20.0, description="speed law gain (34), 1 (paper: 20)")
    gamma_v: GainValue = Field(default=10.0, description="adaptation gain of lambda_hat_v (35) (paper: 10)")
    chi_v: GainValue = Field(default=0.15, description="leakage of lambda_hat_v (35), 1/s (paper: 0.15)")
    k21: GainValue = Field(default=5.0, description="attitude law gain (65), diagonal (paper: 5 I, 10 I, 5 I)")
    k22: GainValue = Field(default=5.0, description="attitude law gain (65), diagonal (paper: 5 I, 15 I, 5 I)")
    k31: GainValue = Field(default=[20.0, 25.0, 25.0], description="rate law gain (61), diagonal "
                           "(paper: diag(20, 25, 25), 5 I, 55 I)")
    k32: GainValue = Field(default=[20.0, 25.0, 25.0], description="rate law gain (61), diagonal "
                           "(paper: diag(20, 25, 25), 5 I, 55 I)")
    gamma_w: GainValue = Field(default=0.25, description="adaptation gain of lambda_hat_w (62), diagonal "
                               "(paper: 0.25)")
    chi_w1: GainValue = Field(default=[1.0, 0.01, 0.01], description="leakage of lambda_hat_w (62), diagonal, "
                              "1/s (paper: diag(1, 0.01, 0.01), 0.01 I, diag(1, 1, 0.01))")
    eta_w: GainValue = Field(default=0.001, description="adaptation gain of g_hat (63) (paper: 0.001)")
    chi_w2: GainValue = Field(default=0.5, description="leakage of g_hat (63) (paper: 0.5)")
    chi_w3: GainValue = Field(default=0.5, description="leakage of g_hat (63), power term (paper: 0.5)")


#: The gains that may switch in time (the error bands are built from the first betas).
SwitchableGain = Literal["k11", "k12", "gamma_v", "chi_v", "k21", "k22", "k31", "k32", "gamma_w", "chi_w1",
                         "eta_w", "chi_w2", "chi_w3"]


class GainSwitch(_Strict):
    """From t > t_s on, gain ``gain`` of UAV ``uav`` takes ``value``."""

    t_s: Real = Field(ge=0.0, description="switch time, s")
    uav: Count = Field(ge=1, description="UAV number (1-based; at most the number of UAVs)")
    gain: SwitchableGain = Field(description="the gain that switches (beta1..beta4 may not: the error bands "
                                 "are built from them)")
    value: Real | list[Real] = Field(description="its new value for that UAV: a number, or [a, b, c] "
                                     "for a diagonal gain")


class RBFSpec(_Strict):
    """Gaussian RBF network: centres on the grid of the per-input axes, one width per input."""

    centres: list[list[Real]] = Field(description="centres along each input axis (the grid is their product)")
    widths: list[Real] = Field(description="one width per input, in the input's unit")


_RBF_SPEED = RBFSpec(centres=[[20.0, 40.0, 60.0, 80.0], [-0.2, 0.0, 0.2], [-0.1, 0.0, 0.1]],
                     widths=[20.0, 0.2, 0.1])
_RBF_RATE = RBFSpec(centres=[[-1.0, 0.0, 1.0]] * 3, widths=[1.0, 1.0, 1.0])


class BaselineSpec(_Strict):
    """The comparison controller (``law: baseline``; docs/analysis.md): command-filtered
    backstepping with linear gains. Each gain is a number (all UAVs) or one per UAV;
    k_att and k_rate may also be per axis ([roll, pitch, yaw] / [p, q, r], or per UAV
    [[a, b, c], ...]). beta1..beta4 default to the prescribed-time law's (controller.gains)."""

    k_v: Real | list[Real] = Field(default=2.0, description="speed loop gain, 1/s")
    k_vi: Real | list[Real] = Field(default=0.0, description="speed integral gain, 1/s^2 (0: none)")
    k_att: GainValue = Field(default=5.0, description="attitude loop gain, 1/s")
    k_rate: GainValue = Field(default=25.0, description="rate loop gain, 1/s")
    filter_tau_s: Real = Field(default=0.01, gt=0.0, description="first-order command filter time constant, s")
    cross_term: Flag = Field(default=True, description="include the backstepping cross term")
    sampling: Literal["periodic", "scenario"] = Field(
        default="periodic", description="periodic: send every step whatever triggers.kind says (the paper's "
        "Fig. 3 comparison is sampled); scenario: the scenario's trigger rule")
    beta1: Real | list[Real] | None = Field(default=None, description="null: controller.gains.beta1")
    beta2: Real | list[Real] | None = Field(default=None, description="null: controller.gains.beta2")
    beta3: Real | list[Real] | None = Field(default=None, description="null: controller.gains.beta3")
    beta4: Real | list[Real] | None = Field(default=None, description="null: controller.gains.beta4")


class ControllerSpec(_Strict):
    """The law and its options (docs/controller.md section 9 says what each does). Every field has
    the project's recommended value as default, so `controller: {}` flies the prescribed-time law.
    ``law: baseline`` flies the comparison controller of the ``baseline`` block (it takes its
    consensus weights from ``gains`` unless given; Tc_s is the instant after which both are scored)."""

    law: str = Field(default="ptetc", min_length=1, description="ptetc: the paper's prescribed-time law; "
                     "baseline: the comparison controller; or your own: 'package.module:Class', "
                     "'file.py:Class' or a name of the entry-point group ptetc_fdm.laws (docs/controllers.md)")
    params: dict = Field(default={}, description="settings of your own law, validated by its Params model "
                         "(not used by ptetc and baseline, whose settings are the fields here)")
    baseline: BaselineSpec = Field(default=BaselineSpec(), description="gains of law: baseline")
    surface_law: Literal["certainty_equivalence", "paper"] = Field(
        default="certainty_equivalence", description="surfaces: certainty equivalence -B^-1 u2, or the "
        "paper's (60) as read (diverges, docs/controller.md 3)")
    neighbour: Literal["model", "finite_difference", "none"] = Field(
        default="model", description="what neighbours' rates are taken as (docs/controller.md 4)")
    band_mapping: Literal["network", "agent"] = Field(
        default="network", description="state bands to consensus-error bands (docs/controller.md 5): network "
        "keeps every state in band; agent is the paper-notes' per-UAV mapping")
    filter_init: Literal["rate", "virtual"] = Field(default="rate", description="command filter start: "
                                                    "the body rates, or the virtual control xi(0)")
    cross_term: Flag = Field(default=True, description="the (P R2^-1)^T Phi term of (61); false for bands "
                             "narrower than ~5 deg (docs/controller.md 7c)")
    cross_term_limit_radps2: Real = Field(
        default=0.0, ge=0.0, description="clip each axis of the cross term to +-this, rad/s^2; 0: unbounded "
        "(the paper). The term grows like 1/margin^3 at a band edge: 1000 lets the far starts of "
        "scenarios/stress.yaml fly and leaves paper.yaml's logs unchanged (docs/controller.md 11)")
    gain_cap: Real = Field(default=0.5, ge=0.0, description="sampled-data cap |feedback| <= (gain_cap/dt)|x|, "
                           "1; 0: none (the paper's law; docs/controller.md 7b)")
    check_loop_gain: Flag = Field(default=True, description="refuse a neighbour loop gain >= 1 "
                                  "(docs/controller.md 4)")
    initial_lambda_v: Real = Field(default=0.0, description="lambda_hat_v(0)")
    initial_lambda_w: Real = Field(default=0.0, description="lambda_hat_w(0), every axis")
    initial_g_hat: Real = Field(default=0.0, description="g_hat(0)")
    constants: LawConstantsSpec = Field(default=LawConstantsSpec(), description="team-wide constants")
    gains: GainsSpec = Field(default=GainsSpec(), description="gains of the law")
    switches: tuple[GainSwitch, ...] = Field(default=(), description="gain changes in time",
                                             examples=[[{"t_s": 10.0, "uav": 2, "gain": "k11", "value": 15.0}]])
    rbf_speed: RBFSpec = Field(default=_RBF_SPEED, description="speed network over (V m/s, alpha rad, "
                               "beta rad) (not given; docs/controller.md 2)")
    rbf_rate: RBFSpec = Field(default=_RBF_RATE, description="rate network over (p, q, r) rad/s, shared by "
                              "the axes (not given)")
    command_filter: CommandFilterSpec = Field(
        default=CommandFilterSpec(), description="the actuator limits' command filter with a compensating "
        "signal (docs/actuators.md; law ptetc only)")


class Analysis(_Strict):
    """Bands the tracking errors x_i - x_d must settle into (the summary's settling times),
    and whether a run draws its figures."""

    settle_speed_mps: Real = Field(default=0.5, gt=0.0, description="speed settling band, m/s")
    settle_angle_deg: Real = Field(default=0.5, gt=0.0, description="attitude settling band, deg")
    figures: Flag = Field(default=True, description="draw the run's figures/ (shown in report.html too); "
                          "false: none, for batches of runs (`ptetc plot RUN` draws them later)")


# The sections in their own modules (they build on the types above).
from ptetc_fdm.scenario.network import Network  # noqa: E402
from ptetc_fdm.scenario.sensors import Sensors  # noqa: E402


class Scenario(_Strict):
    """A scenario file, validated and immutable (:func:`load`): the UAVs, what they are
    commanded, the plant, and the controller (closed loop, `ptetc run`) or the open-loop
    inputs (`ptetc crosscheck`). SI units inside except where a field's name says otherwise
    (``_deg``). :meth:`with_changes` makes changed copies."""

    name: str = Field(description="name of the scenario, also of its default run directories: letters, "
                      "digits, '_', '-', '.', not starting with '.', at most 100 characters", examples=["paper"])
    description: str = Field(default="", description="free text")
    expected: Literal["completes", "stops"] = Field(
        default="completes", description="how `ptetc run` of this file (its trigger and law) is expected to "
        "end on either plant: completes (to duration_s) or stops (a band exit or a non-finite value; "
        "`ptetc run` then says on its last line that the stop was expected)")
    aircraft: str = Field(default="ptetc_uav", description="aircraft name: a folder <name>/ with "
                          "coefficients.yaml (and <name>.xml for JSBSim), looked for in --aircraft-dir, "
                          "PTETC_AIRCRAFT_PATH, the project's aircraft/ and the package data (docs/install.md)")
    rate_convention: Literal["per_rad_s", "nondimensional"] | None = Field(
        default=None, description="how the rate derivatives multiply the rates; null: the coefficient file's")
    plant: Literal["analytic", "jsbsim"] = Field(default="analytic", description="the plant flown "
                                                 "(`ptetc run --plant` overrides)")
    environment: Literal["matched", "standard"] = Field(
        default="matched", description="JSBSim environment: matched to the analytic model, or standard "
        "atmosphere, WGS84 gravity, rotating Earth")
    dt_s: Real = Field(gt=0.0, description="fixed step of plant and controller, s", examples=[0.001])
    duration_s: Real = Field(gt=0.0, description="length of the run, s", examples=[40.0])
    seed: Count = Field(default=0, ge=0, description="random seed (every random stream: sensors, links, "
                        "turbulence; docs/realism.md)")
    log_every: Count = Field(default=1, ge=1, description="log every k-th step in log.csv (events.csv keeps "
                             "every event); at most the number of steps")
    uavs: tuple[InitialState, ...] = Field(min_length=1, description="the UAVs, numbered 1, 2, ... in order")
    open_loop: OpenLoop | None = Field(default=None, description="open-loop inputs (needed by `ptetc crosscheck`)")
    crosscheck: CrossCheck = Field(default=CrossCheck(), description="cross-check tolerances")
    reference: Reference = Field(default=Reference(), description="the leader's commands")
    topology: dict[str, Any] | None = Field(
        default=None, description="communication graph: {edges: [[i, j], ...] or [[i, j, weight], ...] | "
        "adjacency: N x N, directed: false, leader: [UAV numbers] or {uav: weight}}; null: the line "
        "1-2-3 with every UAV seeing the leader (3 UAVs only)",
        examples=[{"edges": [[1, 2], [2, 3]], "leader": [1, 2, 3]}])
    disturbances: Disturbance = Field(default=Disturbance(), description="disturbances of eq. (1)")
    triggers: Triggers = Field(default=Triggers(), description="event-trigger rule and thresholds")
    controller: ControllerSpec | None = Field(default=None, description="the controller (needed by `ptetc run`)")
    analysis: Analysis = Field(default=Analysis(), description="settling bands of the summary; the "
                              "run's figures or none")
    wind: Wind | None = Field(default=None, description="wind, gusts and turbulence (docs/wind.md); null: "
                              "still air")
    stop_on_band_exit: Flag = Field(default=True, description="stop the run when a state leaves its band "
                                    "(false: count the violations)")
    mismatch: Mismatch | None = Field(default=None, description="the controller's model of the aircraft "
                                      "scaled against the plant's (scenario/mismatch.py); null: exact")
    sensors: Sensors | None = Field(default=None, description="sensor errors between the plant and the law "
                                    "(docs/realism.md); null: exact measurements")
    network: Network | None = Field(default=None, description="links of the commands and the neighbour "
                                    "broadcasts (docs/realism.md); null: instantaneous and lossless")
    actuators: ActuatorChanges | None = Field(default=None, description="changes to the aircraft's actuators "
                                              "(scenario/actuators.py); null: the coefficient file's")

    #: Set by load(): where the file came from (for error messages); not a field of the file.
    source: SkipJsonSchema[str] = Field(default="<memory>", exclude=True)

    @field_validator("name")
    @classmethod
    def _file_name(cls, name: str) -> str:
        if not _NAME.fullmatch(name):
            raise ValueError("must be a file name (letters, digits, '_', '-', '.', not starting with '.', at most "
                             "100 characters): it names the run directories")
        return name

    @field_validator("aircraft")
    @classmethod
    def _aircraft_exists(cls, name: str) -> str:
        try:
            find_aircraft(name)
        except ConfigError as err:
            raise ValueError(err.reason if err.field else str(err)) from None
        return name

    @field_validator("duration_s")
    @classmethod
    def _steps_fit(cls, duration, info):
        dt = info.data.get("dt_s")
        if dt is None:                              # dt_s itself is wrong: said there
            return duration
        if dt > duration:
            raise ValueError(f"shorter than one step (dt_s = {dt:g})")
        if duration / dt > MAX_STEPS:
            raise ValueError(f"duration_s / dt_s = {duration / dt:.3g} steps, more than {MAX_STEPS:.0e}: "
                             "raise dt_s or shorten duration_s")
        return duration

    @field_validator("log_every")
    @classmethod
    def _logged(cls, every, info):
        if "dt_s" in info.data and "duration_s" in info.data:
            steps = int(round(info.data["duration_s"] / info.data["dt_s"]))
            if every > steps:
                raise ValueError(f"larger than the {steps} steps of the run (nothing after t = 0 "
                                 "would be logged)")
        return every

    @field_validator("topology")
    @classmethod
    def _topology(cls, spec, info):
        from ptetc_fdm.scenario.topology import Topology
        uavs = info.data.get("uavs")                # checked against the UAV count when that is known
        return None if spec is None else _check_spec(Topology.from_data, spec, len(uavs) if uavs else None)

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
            raise disturbance_error(self.source, err) from None

    @model_validator(mode="after")
    def _switched_uavs_exist(self):
        for i, sw in enumerate(self.controller.switches if self.controller else ()):
            if sw.uav > self.n_uav:
                raise ValueError(f"controller.switches[{i}].uav: UAV {sw.uav} does not exist "
                                 f"(there are {self.n_uav})")
        return self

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
        """(N, 12) initial states in SI. Under wind, V_mps, alpha_deg and beta_deg are air data
        in the wind of t = 0: the body velocity (ground-relative) is theirs plus R1^T w(0)."""
        x0 = np.stack([u.state() for u in self.uavs])
        if self.wind is not None:
            from ptetc_fdm.aircraft.model import body_to_ned, matTvec
            w0 = np.tile(self.wind.initial_ned_mps(), (self.n_uav, 1))
            x0[:, 3:6] += matTvec(body_to_ned(np.ascontiguousarray(x0[:, 6:9])), w0)
        return x0

    def wind_spec(self):
        """The world's WindSpec of the wind section (None: still air); a series file must be
        the steps of dt_s from 0 and cover the run."""
        return None if self.wind is None else self.wind.spec(self.source, self.n_uav, self.seed,
                                                             self.dt_s, self.duration_s)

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


def disturbance_error(source: str, err: ValueError) -> ConfigError:
    """A DisturbanceError as a ConfigError whose field is the file's key (d_v[2][x] ->
    disturbances.d_v_mps2[2][x]: UAV 2, body x)."""
    field = getattr(err, "field", "")
    for short, key in (("d_v", "d_v_mps2"), ("d_w", "d_w_radps2")):
        if field.startswith(short):
            field = key + field[len(short):]
    return ConfigError(source, "disturbances" + (f".{field}" if field else ""), getattr(err, "reason", str(err)))


def load(path: str | Path) -> Scenario:
    """Read and validate a scenario file, or a shipped scenario by name ('paper':
    ptetc_fdm.data.named_file; a file of that name comes first).

    Raises
    ------
    ConfigError
        One problem (the file itself: missing, unreadable, not YAML, not a mapping), or
        ConfigErrors with every problem of the fields found (each naming file, field, reason).
    """
    from ptetc_fdm.data import is_name, named_file, shipped_names

    found = named_file(path)
    if is_name(path) and not found.exists():
        raise ConfigError(path, "", "scenario file not found, nor a shipped scenario ("
                          + ", ".join(shipped_names()) + ")")
    raw = read_mapping(found, "scenario file")
    return _validate(raw, str(found if found != Path(path) else path))


def _validate(raw: dict, source: str) -> Scenario:
    """Scenario from raw data; every problem found (bad numbers, then pydantic's) in one ConfigErrors."""
    problems = {}                                   # field -> reason, in the order found
    if "source" in raw:                             # set by the loader, not by the file
        problems["source"] = "unknown key (the loader sets it)"
    numbers = bad_numbers(raw)
    if numbers and numbers[0][0] == ():             # too big to look at: nothing else is said
        raise ConfigError(source, "", numbers[0][1])
    for loc, reason in numbers:
        problems.setdefault(_field_path(loc), reason)
    try:
        scenario = Scenario.model_validate(raw)
    except ValidationError as exc:
        errors = exc.errors()
        for err in errors:
            # a list with a bad item is not also "too short" (pydantic says so after dropping it)
            if err["type"] == "too_short" and any(
                    e["loc"][:len(err["loc"])] == err["loc"] and e is not err for e in errors):
                continue
            field, reason = _field_path(err["loc"]), _reason(err)
            if not err["loc"] and ": " in reason:   # a check of the whole scenario names its field
                field, reason = reason.split(": ", 1)
            problems.setdefault(field, reason)
    if problems:
        raise_all(ConfigError(source, field, reason) for field, reason in problems.items())
    return scenario.model_copy(update={"source": source})


_UNION_TAGS = ("float", "int", "bool", "str", "none")


def _field_path(loc: tuple) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        elif str(item) in _UNION_TAGS or str(item).startswith("function-") or "[" in str(item):
            continue                    # pydantic's names of union members and validators
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts) or "(top level)"


def _reason(err: dict) -> str:
    kind = err["type"]
    if kind == "extra_forbidden":
        return "unknown key" + _suggestion(err["loc"])
    if kind == "missing":
        return "required field is missing"
    if kind in ("float_type", "int_type") and isinstance(err.get("input"), bool):
        return f"expected a number, got the boolean {str(err['input']).lower()} (booleans are not numbers)"
    msg = err["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if "input" in err and not isinstance(err["input"], (dict, list, tuple)) and "(got " not in msg \
            and ", got " not in msg:
        shown = repr(err["input"])
        return f"{msg} (got {shown[:60]})"
    return msg


def _suggestion(loc: tuple) -> str:
    """' (did you mean ...?)' or ' (allowed: ...)' for the unknown key at the end of ``loc``."""
    model = Scenario
    for item in loc[:-1]:
        if isinstance(item, int):
            continue
        field = model.model_fields.get(item) if model is not None else None
        model = _model_in(field.annotation) if field is not None else None
    if model is None:
        return ""
    allowed = list(model.model_fields)
    close = difflib.get_close_matches(str(loc[-1]), allowed, n=1, cutoff=0.6)
    if close:
        return f" (did you mean '{close[0]}'?)"
    return f" (allowed: {', '.join(allowed)})" if len(allowed) <= 12 else ""


def _model_in(annotation):
    """The pydantic model class inside a field's type (X, X | None, tuple[X, ...]), or None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in typing.get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None
