"""The event-triggered prescribed-time law of Han et al. 2025, Section 3.2.

One function per equation, vectorised over the N UAVs of a team (arrays
with the UAV on the first axis), pure functions over arrays in the numpy
subset numba compiles. :func:`control_step` is the per-step kernel that
chains them; :class:`PTETCController` holds its parameters and state.

Signs and readings follow ../shared/docs/paper-notes.md sections 3-5; every
deviation from the paper is listed in docs/controller.md.

Units: SI and radians. Variable order of the constrained states and of the
error bands: (V, roll, pitch, yaw).

What a UAV uses: its own measured state (the plant's observation), the
reference (V_d, phi_d and derivatives: known to every UAV with a leader
link b_i > 0; the others do not need it, see :func:`speed_drift_fv`), the
time-varying bands (design functions known in advance), and what its
neighbours j with a_ij > 0 broadcast about themselves
(:func:`neighbour_packet`): their speed and attitude, their attitude rate
R2(phi_j)^-1 w_j (exactly measurable) and their model-based speed rate
computed from their own measured state and their own held thrust.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ptetc_fdm.aircraft import AircraftParams
from ptetc_fdm.control.filters import filter_rate, sig
from ptetc_fdm.control.gains import Gains, GainSchedule, LawConstants
from ptetc_fdm.control.rbf import RBFNet, energy
from ptetc_fdm.control.transform import band_margin, transition
from ptetc_fdm.model import (aero_force, aero_moment, body_to_ned, control_matrix, cross,
                             euler_rate_matrix, euler_rate_matrix_inv, inertia, matTvec, matvec)

#: Constrained variables, in the order of the band arrays' last axis.
BAND_VARIABLES = ("V", "roll", "pitch", "yaw")
BAND_UNITS = ("mps", "rad", "rad", "rad")

# Options (ints, so compiled kernels accept them).
SURFACE_PAPER = 0           # eq. (60) as read in paper-notes section 5
SURFACE_CE = 1              # certainty equivalence: delta = -B^-1 u2
SURFACE_LAWS = {"paper": SURFACE_PAPER, "certainty_equivalence": SURFACE_CE}

NEIGHBOUR_MODEL = 0         # neighbours send model-based V_dot and measured R2^-1 w
NEIGHBOUR_NONE = 1          # neighbours' error rates taken as zero (a disturbance)
NEIGHBOUR_FD = 2            # one-step-old finite differences (the notes' unstable choice)
NEIGHBOUR_MODES = {"model": NEIGHBOUR_MODEL, "none": NEIGHBOUR_NONE,
                   "finite_difference": NEIGHBOUR_FD}

FILTER_INIT_RATE = 0        # w_d(0) = w(0): the filter starts at the measured rate
FILTER_INIT_XI = 1          # w_d(0) = xi(0): the filter starts at the virtual control
FILTER_INITS = {"rate": FILTER_INIT_RATE, "virtual": FILTER_INIT_XI}

BAND_MAPPING_AGENT = "agent"      # m = beta (band), the notes' choice
BAND_MAPPING_NETWORK = "network"  # m = H (band): keeps the states in band (M-matrix)
BAND_MAPPINGS = (BAND_MAPPING_AGENT, BAND_MAPPING_NETWORK)

#: Per-step signals the kernel writes, (name with unit, ...), one column each.
SIGNAL_NAMES = (
    "e_v_mps", "Phi_v_spm", "p_v_s2pm2", "u1_pm", "T_cmd_N", "lam_v", "Vdot_hat_mps2",
    "e_roll_rad", "e_pitch_rad", "e_yaw_rad",
    "Phi_roll_prad", "Phi_pitch_prad", "Phi_yaw_prad",
    "xi_p_radps", "xi_q_radps", "xi_r_radps",
    "wd_p_radps", "wd_q_radps", "wd_r_radps",
    "ew_p_radps", "ew_q_radps", "ew_r_radps",
    "u2_p_radps2", "u2_q_radps2", "u2_r_radps2",
    "da_cmd_rad", "de_cmd_rad", "dr_cmd_rad",
    "lam_w_p", "lam_w_q", "lam_w_r", "g_hat",
)
SIG = {name: k for k, name in enumerate(SIGNAL_NAMES)}
N_SIGNALS = len(SIGNAL_NAMES)


# ---------------------------------------------------------------- containers
class Graph(NamedTuple):
    """Communication graph: a_ij > 0 when UAV i receives from UAV j (N, N), b_i > 0
    when UAV i receives the reference (N,)."""

    adjacency: np.ndarray
    leader: np.ndarray


class ReferenceSamples(NamedTuple):
    """The leader's commands on the time grid: V_d, V_d_dot (K,), phi_d, phi_d_dot (K, 3)."""

    V_d: np.ndarray
    V_d_dot: np.ndarray
    att_d: np.ndarray
    att_d_dot: np.ndarray


class StateBands(NamedTuple):
    """State constraints lo < x < hi on the grid, (K, N, 4) over (V, roll, pitch, yaw),
    with exact time derivatives."""

    lo: np.ndarray
    hi: np.ndarray
    lo_dot: np.ndarray
    hi_dot: np.ndarray


class ErrorBands(NamedTuple):
    """Bands -m1 < e < m2 of the consensus errors (eq. 24, 29), (K, N, 4)."""

    m1: np.ndarray
    m2: np.ndarray
    m1_dot: np.ndarray
    m2_dot: np.ndarray


class Thresholds(NamedTuple):
    """Trigger thresholds as the law sees them: a1, a2 (N) for thrust (eq. 31-34),
    a3, a4 (rad) for surfaces (eq. 58-61). Periodic channels have zeros."""

    a1: float
    a2: float
    a3: float
    a4: float


class LawOptions(NamedTuple):
    """surface_law (SURFACE_*), neighbour (NEIGHBOUR_*), filter_init (FILTER_INIT_*),
    cross_term (1.0: the (P R2^-1)^T Phi_phi term of eq. 61 as in the paper; 0.0 drops it),
    gain_cap (rho >= 0: the sampled-data cap of :func:`capped_feedback`; 0 is the paper)."""

    surface_law: int
    neighbour: int
    filter_init: int
    cross_term: float
    gain_cap: float


class ControllerState(NamedTuple):
    """The law's own states (mutated in place), plus memory for finite differences."""

    lam_v: np.ndarray      # (N,)   lambda_hat_v of eq. (35)
    lam_w: np.ndarray      # (N, 3) lambda_hat_w of eq. (62), one per axis
    g_hat: np.ndarray      # (N,)   g_hat_w of eq. (63)
    w_d: np.ndarray        # (N, 3) filter state of eq. (66), rad/s
    prev_V: np.ndarray     # (N,)   last step's speeds (finite-difference option)
    prev_att: np.ndarray   # (N, 3) last step's attitudes (finite-difference option)
    steps: np.ndarray      # (1,)   steps taken so far


def new_state(n_uav: int, lam_v0: float = 0.0, lam_w0: float = 0.0, g_hat0: float = 0.0):
    """Zeroed controller state with the given initial adaptive estimates."""
    return ControllerState(
        lam_v=np.full(n_uav, float(lam_v0)), lam_w=np.full((n_uav, 3), float(lam_w0)),
        g_hat=np.full(n_uav, float(g_hat0)), w_d=np.zeros((n_uav, 3)),
        prev_V=np.zeros(n_uav), prev_att=np.zeros((n_uav, 3)), steps=np.zeros(1, dtype=np.int64))


# ---------------------------------------------------------------- small linear algebra
def inv3(a):
    """Batched inverse of (N, 3, 3) matrices (adjugate formula)."""
    n = a.shape[0]
    out = np.empty((n, 3, 3))
    c00 = a[:, 1, 1] * a[:, 2, 2] - a[:, 1, 2] * a[:, 2, 1]
    c01 = a[:, 1, 2] * a[:, 2, 0] - a[:, 1, 0] * a[:, 2, 2]
    c02 = a[:, 1, 0] * a[:, 2, 1] - a[:, 1, 1] * a[:, 2, 0]
    det = a[:, 0, 0] * c00 + a[:, 0, 1] * c01 + a[:, 0, 2] * c02
    inv_det = 1.0 / det
    out[:, 0, 0] = c00 * inv_det
    out[:, 1, 0] = c01 * inv_det
    out[:, 2, 0] = c02 * inv_det
    out[:, 0, 1] = (a[:, 0, 2] * a[:, 2, 1] - a[:, 0, 1] * a[:, 2, 2]) * inv_det
    out[:, 1, 1] = (a[:, 0, 0] * a[:, 2, 2] - a[:, 0, 2] * a[:, 2, 0]) * inv_det
    out[:, 2, 1] = (a[:, 0, 1] * a[:, 2, 0] - a[:, 0, 0] * a[:, 2, 1]) * inv_det
    out[:, 0, 2] = (a[:, 0, 1] * a[:, 1, 2] - a[:, 0, 2] * a[:, 1, 1]) * inv_det
    out[:, 1, 2] = (a[:, 0, 2] * a[:, 1, 0] - a[:, 0, 0] * a[:, 1, 2]) * inv_det
    out[:, 2, 2] = (a[:, 0, 0] * a[:, 1, 1] - a[:, 0, 1] * a[:, 1, 0]) * inv_det
    return out


def const_matmul(m, a):
    """m @ a[n] for a constant (3, 3) m and a batch a (N, 3, 3)."""
    out = np.empty_like(a)
    for i in range(3):
        for j in range(3):
            out[:, i, j] = m[i, 0] * a[:, 0, j] + m[i, 1] * a[:, 1, j] + m[i, 2] * a[:, 2, j]
    return out


# ---------------------------------------------------------------- prescribed-time feedback
def pt_feedback(x, k_a, k_b, mu, tc, c_b):
    """pi/(mu Tc) (k_a sig^(1-mu)(x) + c_b k_b sig^(1+mu)(x)): the feedback of eq. (34),
    (61) and (65) (c_b = 1 in 34, 3^(mu/2) in 61 and 65)."""
    return (np.pi / (mu * tc)) * (k_a * sig(x, 1.0 - mu) + c_b * k_b * sig(x, 1.0 + mu))


def capped_feedback(fb, x, cap_rate):
    """Sampled-data gain cap (an implementation choice, off when cap_rate = 0):
    |fb| <= cap_rate |x| elementwise.

    fb is a prescribed-time feedback of x (same sign). Its gain |fb / x| grows
    without bound as x -> 0 (sig^(1-mu)); under sampling with step dt the loop
    overshoots once the gain exceeds ~1/dt and chatters (twice as easily with one
    step of input delay). The cap makes the feedback linear with gain cap_rate
    = rho / dt near zero and leaves it unchanged where its gain is lower; the
    continuous-time law is recovered as dt -> 0.
    """
    if cap_rate <= 0.0:
        return fb
    lim = cap_rate * np.abs(x)
    return np.where(np.abs(fb) > lim, np.sign(fb) * lim, fb)


# ---------------------------------------------------------------- consensus errors
def consensus_weight(adjacency, leader, beta_lead, beta_nb):
    """beta_v = beta1 b_i + beta2 sum_j a_ij (below eq. 36); beta_phi likewise (below eq. 64)."""
    return beta_lead * leader + beta_nb * np.sum(adjacency, axis=1)


def consensus_error(x, x_d, adjacency, leader, beta_lead, beta_nb):
    """Eq. (23) for speeds x (N,) and eq. (28) for attitudes x (N, 3):

        e_i = beta_lead b_i (x_i - x_d) + beta_nb sum_j a_ij (x_i - x_j)

    The paper writes beta1 (x_i - x_d) for every UAV, i.e. b_i = 1.
    """
    deg = np.sum(adjacency, axis=1)
    if x.ndim == 1:
        return beta_lead * leader * (x - x_d) + beta_nb * (deg * x - adjacency @ x)
    lead = (beta_lead * leader).reshape(-1, 1)
    nb = beta_nb.reshape(-1, 1)
    return lead * (x - x_d.reshape(1, -1)) + nb * (deg.reshape(-1, 1) * x - adjacency @ x)


def consensus_feedforward(x_d_dot, nb_rate_sum, leader, beta_lead, beta_nb):
    """The known part of e_dot besides beta x_i_dot (eq. 36, 64):

        e_i_dot = beta_i x_i_dot - [beta_lead b_i x_d_dot + beta_nb sum_j a_ij x_j_dot]

    returns the bracket. ``nb_rate_sum`` = sum_j a_ij x_j_dot as received.
    With b_i = 1 this is the paper's beta x_d_dot + beta2 sum_j a_ij e_j_dot.
    """
    if nb_rate_sum.ndim == 1:
        return beta_lead * leader * x_d_dot + beta_nb * nb_rate_sum
    return ((beta_lead * leader).reshape(-1, 1) * x_d_dot.reshape(1, -1)
            + beta_nb.reshape(-1, 1) * nb_rate_sum)


# ---------------------------------------------------------------- speed subsystem
def speed_model(ac: AircraftParams, vel, att, speed, alpha, beta):
    """Eq. (9) without the unknown terms: V_dot = gain_T Tx + drift with
    gain_T = u / (m V) and drift = (v^T / V)(R1^T g + F0 / m). Returns (gain_T, drift), (N,) each."""
    n = vel.shape[0]
    grav = np.zeros((n, 3))
    grav[:, 2] = ac.g
    acc = matTvec(body_to_ned(att), grav) + aero_force(ac, speed, alpha, beta) / ac.m
    drift = (vel[:, 0] * acc[:, 0] + vel[:, 1] * acc[:, 1] + vel[:, 2] * acc[:, 2]) / speed
    return vel[:, 0] / (ac.m * speed), drift


def speed_drift_fv(p_v, q_v, beta_v, drift, feedforward):
    """f_v of eq. (34) (and 38): p beta_v (v^T/V)(R1^T g + F0/m) - p [known e_dot part] + q.

    ``feedforward`` is :func:`consensus_feedforward` of the speeds; with b_i = 1 it is
    beta_v V_d_dot + beta2 sum_j a_ij e_vj_dot, the paper's f_v.
    """
    return p_v * beta_v * drift - p_v * feedforward + q_v


def velocity_u1(phi, p, beta_v, lam_v, hh, speed, u_body, mass, f_v, k11, k12, mu, tc,
                varsigma, a1, a2, cap_rate):
    """Intermediate control u1 of eq. (34), signs restored (paper-notes section 4):

        u1 = pi/(mu Tc)(k11 sig^(1-mu)(Phi) + k12 sig^(1+mu)(Phi))
             + (y / Phi) tanh(y / varsigma),     y = Phi^2 p^2 beta^2 lam h^T h / 2
             + Phi p^2 beta^2 / 2
             + tanh(Phi / varsigma) p beta |u| a2 / (m V (1 - a1))
             + f_v

    (y / Phi is computed as Phi p^2 beta^2 lam h^T h / 2: no division.) The first
    line is capped by :func:`capped_feedback` with cap_rate / (1 + a1) (the thrust
    law multiplies u1 by 1 + a1).
    """
    pb2 = (p * beta_v) ** 2
    y = 0.5 * phi * phi * pb2 * lam_v * hh
    fb = capped_feedback(pt_feedback(phi, k11, k12, mu, tc, 1.0), phi, cap_rate / (1.0 + a1))
    return (fb
            + 0.5 * phi * pb2 * lam_v * hh * np.tanh(y / varsigma)
            + 0.5 * phi * pb2
            + np.tanh(phi / varsigma) * p * beta_v * np.abs(u_body) * a2 / (mass * speed * (1.0 - a1))
            + f_v)


def thrust_law(u1, p, beta_v, speed, u_body, mass, a1):
    """Eq. (33): Tx = -(1 + a1) m V u1 / (p beta_v u), so that p beta_v u Tx / (m V) = -(1 + a1) u1."""
    return -(1.0 + a1) * mass * speed * u1 / (p * beta_v * u_body)


def lambda_v_rate(phi, p, beta_v, hh, lam_v, gamma_v, chi_v):
    """Eq. (35): lambda_hat_v_dot = gamma_v Phi^2 p^2 beta^2 h^T h / 2 - chi_v lambda_hat_v."""
    return 0.5 * gamma_v * phi * phi * (p * beta_v) ** 2 * hh - chi_v * lam_v


# ---------------------------------------------------------------- attitude subsystem
def virtual_control(phi, p, q, beta_phi, r2, feedforward, k21, k22, mu, tc, cap_rate):
    """Eq. (65), with the 3^(mu/2) factor of Lemma 2:

        xi = (P R2^-1)^-1 [ -pi/(mu Tc)(k21 sig^(1-mu)(Phi) + 3^(mu/2) k22 sig^(1+mu)(Phi))
                            + p [known e_dot part] - q ],        P = diag(p beta_phi)

    (P R2^-1)^-1 = R2 P^-1. ``feedforward`` = :func:`consensus_feedforward` of the
    attitudes; with b_i = 1 it is beta_phi phi_d_dot + beta4 sum_j a_ij e_phij_dot.
    All (N, 3); r2 is R2 (N, 3, 3). The feedback is capped by :func:`capped_feedback`.
    """
    fb = capped_feedback(pt_feedback(phi, k21, k22, mu, tc, 3.0 ** (0.5 * mu)), phi, cap_rate)
    bracket = -fb + p * feedforward - q
    return matvec(r2, bracket / (p * beta_phi.reshape(-1, 1)))


def rate_drift(ac: AircraftParams, j0, j0_inv, speed, alpha, beta, w):
    """The known rate dynamics f_w = J0^-1 ((J0 w) x w + N0) of eq. (61), (N, 3)."""
    jw = w @ j0.T
    return (-cross(w, jw) + aero_moment(ac, speed, alpha, beta, w)) @ j0_inv.T


def rate_u2(e_w, k31, k32, mu, tc, K_w, lam_w, varsigma, f_w, b_abs_sigma, p_phi, beta_phi,
            r2_inv, phi_phi, w_d_dot, cross_term, cap_rate):
    """Eq. (61), signs as in paper-notes section 5:

        u2 = pi/(mu Tc)(k31 sig^(1-mu)(e_w) + 3^(mu/2) k32 sig^(1+mu)(e_w))
             + (1/2) K_w lam_w tanh(e_w^T K_w lam_w / (2 varsigma))
             + f_w + (1/2) e_w + tanh(e_w / varsigma) |B| sigma_max
             + (P R2^-1)^T Phi_phi - w_d_dot

    lam_w is one estimate per axis, so K_w lam_w is taken elementwise.
    ``b_abs_sigma`` = |B| sigma_max (row sums of |J0^-1 C0| times a4 / (1 - a3)).
    ``cross_term`` scales the (P R2^-1)^T Phi_phi term (1: the paper). The first
    line is capped by :func:`capped_feedback`.
    """
    kl = K_w * lam_w
    s = np.sum(e_w * kl, axis=1)
    pb = p_phi * beta_phi.reshape(-1, 1)
    fb = capped_feedback(pt_feedback(e_w, k31, k32, mu, tc, 3.0 ** (0.5 * mu)), e_w, cap_rate)
    return (fb
            + 0.5 * kl * np.tanh(s / (2.0 * varsigma)).reshape(-1, 1)
            + f_w + 0.5 * e_w + np.tanh(e_w / varsigma) * b_abs_sigma
            + cross_term * matTvec(r2_inv, pb * phi_phi) - w_d_dot)


def surface_paper(b_mat, e_w, u2, g_hat, iota):
    """Eq. (60) as read in paper-notes section 5 (makes the paper's step 76 hold):

        delta = -B^T e_w g^2 s^2 / (|e_w|^2 sqrt(g^2 s^2 + iota^2)),  s = e_w^T u2

    and 0 where e_w = 0. Returns (delta (N, 3), s (N,)).
    """
    s = np.sum(e_w * u2, axis=1)
    ee = np.sum(e_w * e_w, axis=1)
    gs2 = (g_hat * s) ** 2
    safe = np.where(ee > 0.0, ee, 1.0)
    scale = np.where(ee > 0.0, gs2 / (safe * np.sqrt(gs2 + iota * iota)), 0.0)
    return -matTvec(b_mat, e_w) * scale.reshape(-1, 1), s


def surface_ce(b_mat, u2):
    """Certainty equivalence (the alternative of paper-notes section 5): delta = -B^-1 u2."""
    return -matvec(inv3(b_mat), u2)


def lambda_w_rate(e_w, K_w, lam_w, gamma_w, chi_w1):
    """Eq. (62), per axis: lambda_hat_wj_dot = gamma_wj e_wj K_wj / 2 - chi_w1j lambda_hat_wj."""
    return 0.5 * gamma_w * e_w * K_w - chi_w1 * lam_w


def g_hat_rate(s, g_hat, eta_w, chi_w2, chi_w3, mu):
    """Eq. (63): g_hat_dot = eta_w |e_w^T u2| - chi_w2 g_hat - chi_w3 g_hat^(1+mu)."""
    return eta_w * np.abs(s) - chi_w2 * g_hat - chi_w3 * sig(g_hat, 1.0 + mu)


# ---------------------------------------------------------------- neighbour information
def neighbour_packet(ac: AircraftParams, obs, held_thrust, mode, prev_V, prev_att, dt, first):
    """What each UAV broadcasts about itself: (V (N,), V_dot (N,), att (N, 3), att_dot (N, 3)).

    NEIGHBOUR_MODEL: V_dot from its own measured state and the thrust its actuator
    holds (eq. 9 without the unknown terms), att_dot = R2^-1 w (exact, eq. 1).
    NEIGHBOUR_FD: one-step-old finite differences of V and att.
    NEIGHBOUR_NONE: the values are not used (see :func:`neighbour_rate_sums`).
    """
    vel, att, w = obs[:, 3:6], obs[:, 6:9], obs[:, 9:12]
    speed, alpha, beta = obs[:, 12], obs[:, 13], obs[:, 14]
    if mode == NEIGHBOUR_FD:
        if first:
            return speed, np.zeros_like(speed), att, np.zeros_like(att)
        return speed, (speed - prev_V) / dt, att, (att - prev_att) / dt
    gain_t, drift = speed_model(ac, vel, att, speed, alpha, beta)
    return speed, gain_t * held_thrust + drift, att, matvec(euler_rate_matrix_inv(att), w)


def neighbour_rate_sums(adjacency, mode, v_dot, att_dot, V_d_dot, att_d_dot):
    """sum_j a_ij V_j_dot (N,) and sum_j a_ij phi_j_dot (N, 3) as received.

    NEIGHBOUR_NONE takes e_j_dot = 0, i.e. V_j_dot = V_d_dot, phi_j_dot = phi_d_dot.
    """
    if mode == NEIGHBOUR_NONE:
        deg = np.sum(adjacency, axis=1)
        return deg * V_d_dot, deg.reshape(-1, 1) * att_d_dot.reshape(1, -1)
    return adjacency @ v_dot, adjacency @ att_dot


def neighbour_loop_gain(adjacency, leader, beta1, beta2, a1):
    """Spectral radius of the one-step neighbour loop of the speed law.

    With NEIGHBOUR_MODEL, UAV i's thrust at step k contains
    (1 + a1) m V_i / (p beta_v u_i) * p beta2 sum_j a_ij V_j_dot, and V_j_dot
    holds UAV j's thrust of step k-1 with gain u_j / (m V_j). Linearised,
    dT[k] = M dT[k-1] with M = (1 + a1) diag(beta2 / beta_v) A (u/V ~ 1,
    equal masses). The loop is stable only if rho(M) < 1.
    """
    bv = consensus_weight(adjacency, leader, beta1, beta2)
    m = (1.0 + a1) * (beta2 / bv)[:, None] * adjacency
    return float(np.max(np.abs(np.linalg.eigvals(m))))


# ---------------------------------------------------------------- bands
def error_bands(state_bands: StateBands, refs: ReferenceSamples, graph: Graph, gains: Gains,
                mapping: str = BAND_MAPPING_NETWORK) -> ErrorBands:
    """Map the state bands lo < x < hi around the reference x_d to consensus-error
    bands -m1 < e < m2 (eq. 24, 29), on the whole grid.

    With L = x_d - lo, U = hi - x_d (K, N):

    - ``agent`` (paper-notes section 3): m1 = beta L, m2 = beta U, beta = beta_v or
      beta_phi. Exact for one UAV whose neighbours sit on the reference; it does
      not keep the state in band when neighbours deviate.
    - ``network``: m1 = H L, m2 = H U with H = diag(beta) - diag(beta_nb) A, the
      matrix with e = H (x - x_d 1). When every UAV is connected to the leader
      (through the graph), H is a nonsingular M-matrix, H^-1 >= 0 elementwise, so
      -H L < e < H U implies -L < x - x_d < U: keeping each error in its band
      keeps every state in its band, whatever the neighbours do. Needs H L > 0
      and H U > 0 (checked).
    """
    if mapping not in BAND_MAPPINGS:
        raise ValueError(f"band mapping must be one of {BAND_MAPPINGS}, got {mapping!r}")
    a, b = graph.adjacency, graph.leader
    check_graph(graph, gains)
    x_d = np.empty(state_bands.lo.shape)
    x_d_dot = np.empty(state_bands.lo.shape)
    x_d[:, :, 0] = refs.V_d[:, None]
    x_d_dot[:, :, 0] = refs.V_d_dot[:, None]
    x_d[:, :, 1:] = refs.att_d[:, None, :]
    x_d_dot[:, :, 1:] = refs.att_d_dot[:, None, :]
    low = x_d - state_bands.lo
    up = state_bands.hi - x_d
    low_dot = x_d_dot - state_bands.lo_dot
    up_dot = state_bands.hi_dot - x_d_dot
    if np.any(low <= 0.0) or np.any(up <= 0.0):
        raise ValueError("the reference leaves a state band (lo < x_d < hi must hold)")
    mats = []
    for lead, nb in ((gains.beta1, gains.beta2), (gains.beta3, gains.beta4)):
        bw = consensus_weight(a, b, lead, nb)
        if mapping == BAND_MAPPING_AGENT:
            mats.append(np.diag(bw))
        else:
            mats.append(np.diag(bw) - nb[:, None] * a)
    out = []
    for arr in (low, up, low_dot, up_dot):
        m = np.empty_like(arr)
        m[:, :, 0] = arr[:, :, 0] @ mats[0].T
        for j in range(1, 4):
            m[:, :, j] = arr[:, :, j] @ mats[1].T
        out.append(m)
    eb = ErrorBands(*out)
    bad = np.argwhere((eb.m1 <= 0.0) | (eb.m2 <= 0.0))
    if bad.size:
        k, i, j = bad[0]
        raise ValueError(
            f"error band of UAV {i + 1} {BAND_VARIABLES[j]} is empty at grid step {k} with the "
            f"'{mapping}' mapping: reduce beta2/beta4 or widen the neighbours' bands")
    return eb


def check_graph(graph: Graph, gains: Gains) -> None:
    """The graph must have nonnegative weights, no self-loops, and every UAV must be
    reached from the leader (b_i > 0 or a path to such a UAV): then
    H = diag(beta) - diag(beta_nb) A is a nonsingular M-matrix (H^-1 >= 0), which
    the consensus errors (23, 28) need to determine the states and the ``network``
    band mapping needs for its guarantee."""
    a, b = graph.adjacency, graph.leader
    n = a.shape[0]
    if a.shape != (n, n) or b.shape != (n,):
        raise ValueError(f"adjacency must be (N, N) and leader (N,), got {a.shape}, {b.shape}")
    if np.any(a < 0.0) or np.any(b < 0.0):
        raise ValueError("graph weights must be nonnegative")
    if np.any(np.diag(a) != 0.0):
        raise ValueError("the adjacency matrix must have a zero diagonal (no self-loops)")
    for lead, nb in ((gains.beta1, gains.beta2), (gains.beta3, gains.beta4)):
        h = np.diag(consensus_weight(a, b, lead, nb)) - nb[:, None] * a
        ok = np.linalg.matrix_rank(h) == n
        if ok:
            ok = bool(np.all(np.linalg.inv(h) >= -1e-12))
        if not ok:
            raise ValueError("some UAV is not reached from the leader (or beta1/beta3 = 0): "
                             "the consensus errors do not determine the states")


# ---------------------------------------------------------------- the per-step kernel
def control_step(obs, held_thrust, held_surf, dt, ac, j0, j0_inv, adjacency, leader,
                 g: Gains, c: LawConstants, th: Thresholds, opt: LawOptions,
                 rbf_v_c, rbf_v_w, rbf_w_c, rbf_w_w,
                 V_d, V_d_dot, att_d, att_d_dot, m1, m2, m1_dot, m2_dot,
                 st: ControllerState, signals, margins):
    """One step of the whole law for all UAVs: returns (Tx (N,), delta (N, 3)).

    obs (N, 15) is the plant observation; held_* the values the actuators hold;
    V_d, V_d_dot scalars and att_d, att_d_dot (3,) the reference at this time;
    m1..m2_dot (N, 4) the error bands at this time. The controller state st is
    advanced by one explicit-Euler step of dt (eq. 35, 62, 63, 66). Writes the
    per-step signals (N, N_SIGNALS) and the error-band margins (N, 4)
    (min(e + m1, m2 - e): > 0 inside; where <= 0 the outputs are meaningless
    and the caller must stop).
    """
    first = st.steps[0] == 0
    cap_rate = opt.gain_cap / dt
    vel, att, w = obs[:, 3:6], obs[:, 6:9], obs[:, 9:12]
    speed, alpha, beta = obs[:, 12], obs[:, 13], obs[:, 14]
    mu, tc = c.mu, c.Tc

    # Neighbour information (what each UAV can send about itself).
    v_nb, vdot_nb, att_nb, attdot_nb = neighbour_packet(
        ac, obs, held_thrust, opt.neighbour, st.prev_V, st.prev_att, dt, first)
    vdot_sum, attdot_sum = neighbour_rate_sums(adjacency, opt.neighbour, vdot_nb, attdot_nb,
                                               V_d_dot, att_d_dot)

    # ---- speed: eq. (23)-(26), (33)-(35)
    beta_v = consensus_weight(adjacency, leader, g.beta1, g.beta2)
    e_v = consensus_error(v_nb, V_d, adjacency, leader, g.beta1, g.beta2)
    phi_v, p_v, q_v = transition(e_v, m1[:, 0], m2[:, 0], m1_dot[:, 0], m2_dot[:, 0])
    gain_t, drift = speed_model(ac, vel, att, speed, alpha, beta)
    ff_v = consensus_feedforward(V_d_dot, vdot_sum, leader, g.beta1, g.beta2)
    f_v = speed_drift_fv(p_v, q_v, beta_v, drift, ff_v)
    z_v = np.empty((obs.shape[0], 3))
    z_v[:, 0] = speed
    z_v[:, 1] = alpha
    z_v[:, 2] = beta
    hh_v = energy(z_v, rbf_v_c, rbf_v_w)
    u1 = velocity_u1(phi_v, p_v, beta_v, st.lam_v, hh_v, speed, vel[:, 0], ac.m, f_v,
                     g.k11, g.k12, mu, tc, c.varsigma, th.a1, th.a2, cap_rate)
    thrust = thrust_law(u1, p_v, beta_v, speed, vel[:, 0], ac.m, th.a1)

    # ---- attitude: eq. (28)-(29), (64)-(66)
    beta_phi = consensus_weight(adjacency, leader, g.beta3, g.beta4)
    e_a = consensus_error(att_nb, att_d, adjacency, leader, g.beta3, g.beta4)
    phi_a, p_a, q_a = transition(e_a, m1[:, 1:], m2[:, 1:], m1_dot[:, 1:], m2_dot[:, 1:])
    ff_a = consensus_feedforward(att_d_dot, attdot_sum, leader, g.beta3, g.beta4)
    r2 = euler_rate_matrix(att)
    r2_inv = euler_rate_matrix_inv(att)
    xi = virtual_control(phi_a, p_a, q_a, beta_phi, r2, ff_a, g.k21, g.k22, mu, tc, cap_rate)
    if first and opt.filter_init == FILTER_INIT_XI:
        st.w_d[:, :] = xi
    elif first:
        st.w_d[:, :] = w
    w_d = st.w_d.copy()
    w_d_dot = filter_rate(xi, w_d, mu, c.Tf)

    # ---- rates: eq. (59)-(63)
    e_w = w - w_d
    hh_w = energy(w, rbf_w_c, rbf_w_w)
    K_w = e_w * hh_w.reshape(-1, 1)
    f_w = rate_drift(ac, j0, j0_inv, speed, alpha, beta, w)
    b_mat = const_matmul(j0_inv, control_matrix(ac, speed))
    sigma_max = th.a4 / (1.0 - th.a3)
    b_abs_sigma = np.sum(np.abs(b_mat), axis=2) * sigma_max
    u2 = rate_u2(e_w, g.k31, g.k32, mu, tc, K_w, st.lam_w, c.varsigma, f_w, b_abs_sigma,
                 p_a, beta_phi, r2_inv, phi_a, w_d_dot, opt.cross_term, cap_rate)
    s_w = np.sum(e_w * u2, axis=1)
    if opt.surface_law == SURFACE_CE:
        delta = surface_ce(b_mat, u2)
    else:
        delta, s_w = surface_paper(b_mat, e_w, u2, st.g_hat, c.iota)

    # ---- logging
    signals[:, 0] = e_v
    signals[:, 1] = phi_v
    signals[:, 2] = p_v
    signals[:, 3] = u1
    signals[:, 4] = thrust
    signals[:, 5] = st.lam_v
    signals[:, 6] = vdot_nb
    signals[:, 7:10] = e_a
    signals[:, 10:13] = phi_a
    signals[:, 13:16] = xi
    signals[:, 16:19] = w_d
    signals[:, 19:22] = e_w
    signals[:, 22:25] = u2
    signals[:, 25:28] = delta
    signals[:, 28:31] = st.lam_w
    signals[:, 31] = st.g_hat
    margins[:, 0] = band_margin(e_v, m1[:, 0], m2[:, 0])
    margins[:, 1:] = band_margin(e_a, m1[:, 1:], m2[:, 1:])

    # ---- advance the law's states (explicit Euler)
    st.lam_v[:] = st.lam_v + dt * lambda_v_rate(phi_v, p_v, beta_v, hh_v, st.lam_v,
                                                g.gamma_v, g.chi_v)
    st.lam_w[:, :] = st.lam_w + dt * lambda_w_rate(e_w, K_w, st.lam_w, g.gamma_w, g.chi_w1)
    st.g_hat[:] = np.maximum(st.g_hat + dt * g_hat_rate(s_w, st.g_hat, g.eta_w, g.chi_w2,
                                                        g.chi_w3, mu), 0.0)
    st.w_d[:, :] = w_d + dt * w_d_dot
    st.prev_V[:] = speed
    st.prev_att[:, :] = att
    st.steps[0] += 1
    return thrust, delta


# ---------------------------------------------------------------- the controller object
class PTETCController:
    """The law for a team: parameters, state and the per-step call.

    Parameters
    ----------
    aircraft : AircraftParams
        The nominal model (F0, N0, C0, J0 of eq. 9-10), Table 1.
    graph : Graph
    schedule : GainSchedule
    constants : LawConstants
    thresholds : Thresholds
        a1..a4 of the triggers in use (see :meth:`Thresholds` and
        :func:`thresholds_from_triggers`); the law's compensation terms use them.
    refs : ReferenceSamples, error_bands : ErrorBands
        Sampled on the run's time grid (step k uses row k).
    dt : float
        The control step (s), the plant's step.
    surface_law, neighbour, filter_init : str
        Options (see SURFACE_LAWS, NEIGHBOUR_MODES, FILTER_INITS).
    cross_term : bool
        Keep the (P R2^-1)^T Phi_phi term of eq. (61) (the paper); drop it for tight bands.
    gain_cap : float
        rho of :func:`capped_feedback` (0: the paper; 0.5 recommended, docs/controller.md 7b).
    check_loop_gain : bool
        Refuse a neighbour loop gain >= 1 (:func:`neighbour_loop_gain`).
    rbf_v, rbf_w : RBFNet
        Speed network over (V, alpha, beta); rate network over (p, q, r), shared by axes.
    g_hat0, lam_v0, lam_w0 : float
        Initial adaptive estimates.
    """

    def __init__(self, aircraft: AircraftParams, graph: Graph, schedule: GainSchedule,
                 constants: LawConstants, thresholds: Thresholds, refs: ReferenceSamples,
                 error_bands: ErrorBands, dt: float, rbf_v: RBFNet, rbf_w: RBFNet,
                 surface_law: str = "certainty_equivalence", neighbour: str = "model",
                 filter_init: str = "rate", cross_term: bool = True, gain_cap: float = 0.0,
                 g_hat0: float = 0.0,
                 lam_v0: float = 0.0, lam_w0: float = 0.0, check_loop_gain: bool = True):
        for name, value, table in (("surface_law", surface_law, SURFACE_LAWS),
                                   ("neighbour", neighbour, NEIGHBOUR_MODES),
                                   ("filter_init", filter_init, FILTER_INITS)):
            if value not in table:
                raise ValueError(f"{name} must be one of {sorted(table)}, got {value!r}")
        self.aircraft = aircraft
        self.graph = Graph(np.asarray(graph.adjacency, float), np.asarray(graph.leader, float))
        self.n_uav = self.graph.adjacency.shape[0]
        if schedule.n_uav != self.n_uav:
            raise ValueError(f"gains for {schedule.n_uav} UAVs, graph has {self.n_uav}")
        base = schedule.segments[0]
        for seg in schedule.segments[1:]:
            for f in ("beta1", "beta2", "beta3", "beta4"):
                if not np.array_equal(getattr(seg, f), getattr(base, f)):
                    raise ValueError(f"{f} may not switch in time: the error bands are built "
                                     "from the first segment's betas")
        self.schedule = schedule
        self.constants = constants
        self.thresholds = Thresholds(*map(float, thresholds))
        self.refs = refs
        self.bands = error_bands
        self.dt = float(dt)
        self.rbf_v = rbf_v
        self.rbf_w = rbf_w
        self.options = LawOptions(SURFACE_LAWS[surface_law], NEIGHBOUR_MODES[neighbour],
                                  FILTER_INITS[filter_init], 1.0 if cross_term else 0.0,
                                  float(gain_cap))
        if gain_cap < 0.0:
            raise ValueError(f"gain_cap must be >= 0, got {gain_cap}")
        self.init = (lam_v0, lam_w0, g_hat0)
        self.j0 = inertia(aircraft)
        self.j0_inv = np.linalg.inv(self.j0)
        self.signals = np.zeros((self.n_uav, N_SIGNALS))
        self.margins = np.zeros((self.n_uav, 4))
        self.loop_gain = max(
            neighbour_loop_gain(self.graph.adjacency, self.graph.leader, seg.beta1, seg.beta2,
                                self.thresholds.a1) for seg in schedule.segments)
        if check_loop_gain and neighbour != "none" and self.loop_gain >= 1.0:
            raise ValueError(
                f"neighbour loop gain {self.loop_gain:.3f} >= 1: the speed law would amplify "
                "its neighbours' thrust steps (reduce beta2, a1, or use neighbour: none)")
        self.reset()

    def reset(self):
        lam_v0, lam_w0, g_hat0 = self.init
        self.state = new_state(self.n_uav, lam_v0, lam_w0, g_hat0)
        self._seg = 0
        self._gains = self.schedule.segments[0]

    def gains_at(self, t: float) -> Gains:
        """Gains in force at t (advances monotonically through the schedule)."""
        starts = self.schedule.starts
        while self._seg + 1 < len(starts) and t > starts[self._seg + 1]:
            self._seg += 1
            self._gains = self.schedule.segments[self._seg]
        return self._gains

    def compute(self, k: int, t: float, obs, held_thrust, held_surf):
        """Commands (Tx (N,), delta (N, 3)) for grid step k at time t; updates
        ``signals`` and ``margins`` and advances the law's states."""
        r, b = self.refs, self.bands
        return control_step(
            obs, held_thrust, held_surf, self.dt, self.aircraft, self.j0, self.j0_inv,
            self.graph.adjacency, self.graph.leader, self.gains_at(t), self.constants,
            self.thresholds, self.options, self.rbf_v.centres, self.rbf_v.widths,
            self.rbf_w.centres, self.rbf_w.widths,
            r.V_d[k], r.V_d_dot[k], r.att_d[k], r.att_d_dot[k],
            b.m1[k], b.m2[k], b.m1_dot[k], b.m2_dot[k], self.state, self.signals, self.margins)


def thresholds_from_triggers(thrust_trigger, surface_trigger) -> Thresholds:
    """The (a1, a2, a3, a4) the law must use for the given trigger rules."""
    a1, a2 = thrust_trigger.law_thresholds()
    a3, a4 = surface_trigger.law_thresholds()
    return Thresholds(a1, a2, a3, a4)


def build_controller(aircraft: AircraftParams, graph: Graph, schedule: GainSchedule,
                     constants: LawConstants, thrust_trigger, surface_trigger,
                     refs: ReferenceSamples, state_bands: StateBands, dt: float,
                     band_mapping: str = BAND_MAPPING_NETWORK, rbf_v: RBFNet | None = None,
                     rbf_w: RBFNet | None = None, **options) -> PTETCController:
    """Everything a run needs, from the scenario's pieces: maps the state bands to error
    bands (:func:`error_bands`), takes the law's thresholds from the triggers, and passes
    ``options`` (surface_law, neighbour, filter_init, cross_term, gain_cap, g_hat0,
    lam_v0, lam_w0, check_loop_gain) to :class:`PTETCController`."""
    from ptetc_fdm.control.rbf import default_rate_net, default_speed_net
    graph = Graph(np.asarray(graph.adjacency, float), np.asarray(graph.leader, float))
    eb = error_bands(state_bands, refs, graph, schedule.segments[0], band_mapping)
    return PTETCController(aircraft, graph, schedule, constants,
                           thresholds_from_triggers(thrust_trigger, surface_trigger), refs, eb,
                           dt, rbf_v or default_speed_net(), rbf_w or default_rate_net(),
                           **options)
