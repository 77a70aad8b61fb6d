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

from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.control.filters import filter_rate, sig, sig_pair
from ptetc_fdm.control.gains import Gains, GainSchedule, LawConstants
from ptetc_fdm.control.rbf import RBFNet, energy, net_arrays, net_energy
from ptetc_fdm.control.transform import band_margin, transition
from ptetc_fdm.jit import kernel
from ptetc_fdm.aircraft.model import (_aero_force, _aero_force_r3t, _aero_moment, _control_matrix,
                             _cross, _gravity_body, _mtv, _mv, _r1, _r2, _r2_cs, _r2_inv,
                             _mat9, _r2_inv_cs, _r3t_from_velocity, _store3x3,
                             aero_force, aero_moment, body_to_ned, control_matrix, cross,
                             euler_rate_matrix, euler_rate_matrix_inv, inertia, matTvec, matvec,
                             params_array, params_from_array)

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


# ---------------------------------------------------------------- small linear algebra
# One UAV's 3x3 matrices are 9-tuples, row by row (see ptetc_fdm.aircraft.model); vectors 3-tuples.
@kernel
def _inv3_t(a):
    """The inverse of a 3x3 tuple (adjugate formula), row by row."""
    c00 = a[4] * a[8] - a[5] * a[7]
    c01 = a[5] * a[6] - a[3] * a[8]
    c02 = a[3] * a[7] - a[4] * a[6]
    det = a[0] * c00 + a[1] * c01 + a[2] * c02
    inv_det = 1.0 / det
    return (c00 * inv_det,
            (a[2] * a[7] - a[1] * a[8]) * inv_det,
            (a[1] * a[5] - a[2] * a[4]) * inv_det,
            c01 * inv_det,
            (a[0] * a[8] - a[2] * a[6]) * inv_det,
            (a[2] * a[3] - a[0] * a[5]) * inv_det,
            c02 * inv_det,
            (a[1] * a[6] - a[0] * a[7]) * inv_det,
            (a[0] * a[4] - a[1] * a[3]) * inv_det)


@kernel(inline=True)
def _row9(a, i):
    """a[i] of an (N, 3, 3) array as a 9-tuple."""
    return (a[i, 0, 0], a[i, 0, 1], a[i, 0, 2], a[i, 1, 0], a[i, 1, 1], a[i, 1, 2],
            a[i, 2, 0], a[i, 2, 1], a[i, 2, 2])


@kernel(inline=True)
def _row3(a, i):
    """a[i] of an (N, 3) array as a 3-tuple."""
    return a[i, 0], a[i, 1], a[i, 2]


@kernel
def _mm_t(m, a):
    """m @ a for 3x3 tuples."""
    return (m[0] * a[0] + m[1] * a[3] + m[2] * a[6], m[0] * a[1] + m[1] * a[4] + m[2] * a[7],
            m[0] * a[2] + m[1] * a[5] + m[2] * a[8],
            m[3] * a[0] + m[4] * a[3] + m[5] * a[6], m[3] * a[1] + m[4] * a[4] + m[5] * a[7],
            m[3] * a[2] + m[4] * a[5] + m[5] * a[8],
            m[6] * a[0] + m[7] * a[3] + m[8] * a[6], m[6] * a[1] + m[7] * a[4] + m[8] * a[7],
            m[6] * a[2] + m[7] * a[5] + m[8] * a[8])


@kernel
def inv3(a):
    """Batched inverse of (N, 3, 3) matrices (adjugate formula)."""
    n = a.shape[0]
    out = np.empty((n, 3, 3))
    for i in range(n):
        _store3x3(out, i, _inv3_t(_row9(a, i)))
    return out


@kernel
def const_matmul(m, a):
    """m @ a[n] for a constant (3, 3) m and a batch a (N, 3, 3)."""
    out = np.empty(a.shape)
    mt = _mat9(m)
    for i in range(a.shape[0]):
        _store3x3(out, i, _mm_t(mt, _row9(a, i)))
    return out


# ---------------------------------------------------------------- prescribed-time feedback
@kernel
def pt_feedback(x, k_a, k_b, mu, tc, c_b):
    """pi/(mu Tc) (k_a sig^(1-mu)(x) + c_b k_b sig^(1+mu)(x)): the feedback of eq. (34),
    (61) and (65) (c_b = 1 in 34, 3^(mu/2) in 61 and 65). Elementwise (numbers or arrays);
    the two powers come from one logarithm (:func:`ptetc_fdm.control.filters.sig_pair`)."""
    lo, hi = sig_pair(x, 1.0 - mu, 1.0 + mu)
    return (np.pi / (mu * tc)) * (k_a * lo + c_b * k_b * hi)


@kernel
def lemma2_factor(mu):
    """3^(mu/2): the factor of k_b in the feedback of eq. (61) and (65) (Lemma 2, n = 3)."""
    return 3.0 ** (0.5 * mu)


@kernel
def capped_feedback(fb, x, cap_rate):
    """Sampled-data gain cap (an implementation choice, off when cap_rate = 0):
    |fb| <= cap_rate |x| elementwise.

    fb is a prescribed-time feedback of x (same sign). Its gain |fb / x| grows
    without bound as x -> 0 (sig^(1-mu)); under sampling with step dt the loop
    overshoots once the gain exceeds ~1/dt and chatters (twice as easily with one
    step of input delay). The cap makes the feedback linear with gain cap_rate
    = rho / dt near zero and leaves it unchanged where its gain is lower; the
    continuous-time law is recovered as dt -> 0.

    (Written sign(fb) min(|fb|, cap_rate |x|): equal to fb where the cap does not
    act, and valid for numbers as well as arrays.)
    """
    if cap_rate <= 0.0:
        return fb
    return np.sign(fb) * np.minimum(np.abs(fb), cap_rate * np.abs(x))


# ---------------------------------------------------------------- consensus errors
# The graph enters through the links i <- j with a_ij != 0 (compressed rows: ptr (N+1,),
# j (L,), a_ij (L,)), so a step costs O(links), not O(N^2). The functions taking the
# (N, N) adjacency are the same equations for callers that hold the matrix.
@kernel
def graph_links(adjacency):
    """The nonzero a_ij of each row i, in increasing j: (ptr (N+1,), j (L,), a_ij (L,))."""
    n = adjacency.shape[0]
    count = 0
    for i in range(n):
        for j in range(n):
            if adjacency[i, j] != 0.0:
                count += 1
    ptr = np.empty(n + 1, dtype=np.int64)
    idx = np.empty(count, dtype=np.int64)
    w = np.empty(count)
    count = 0
    for i in range(n):
        ptr[i] = count
        for j in range(n):
            if adjacency[i, j] != 0.0:
                idx[count] = j
                w[count] = adjacency[i, j]
                count += 1
    ptr[n] = count
    return ptr, idx, w


@kernel(inline=True)
def _degree(links, i):
    """sum_j a_ij."""
    ptr, idx, w = links
    deg = 0.0
    for m in range(ptr[i], ptr[i + 1]):
        deg += w[m]
    return deg


@kernel(inline=True)
def _received(links, i, x):
    """sum_j a_ij x_j for x (N,)."""
    ptr, idx, w = links
    s = 0.0
    for m in range(ptr[i], ptr[i + 1]):
        s += w[m] * x[idx[m]]
    return s


@kernel(inline=True)
def _received_col(links, i, x, c):
    """sum_j a_ij x_jc for x (N, m)."""
    ptr, idx, w = links
    s = 0.0
    for m in range(ptr[i], ptr[i + 1]):
        s += w[m] * x[idx[m], c]
    return s


@kernel
def _consensus_term(lead, x_i, x_d, nb, deg, received):
    """One entry of eq. (23)/(28): lead (x_i - x_d) + nb (deg x_i - sum_j a_ij x_j),
    with lead = beta_lead b_i, nb = beta_nb, deg = sum_j a_ij."""
    return lead * (x_i - x_d) + nb * (deg * x_i - received)


@kernel(inline=True)
def _weight_1(links, i, leader, beta_lead, beta_nb):
    """consensus_weight of UAV i."""
    return beta_lead[i] * leader[i] + beta_nb[i] * _degree(links, i)


@kernel(inline=True)
def _error_1(links, i, x, x_d, leader, beta_lead, beta_nb):
    """consensus_error of UAV i for x (N,)."""
    return _consensus_term(beta_lead[i] * leader[i], x[i], x_d, beta_nb[i], _degree(links, i),
                           _received(links, i, x))


@kernel(inline=True)
def _error_col(links, i, x, c, x_d_c, leader, beta_lead, beta_nb):
    """consensus_error of UAV i, column c, for x (N, m)."""
    return _consensus_term(beta_lead[i] * leader[i], x[i, c], x_d_c, beta_nb[i],
                           _degree(links, i), _received_col(links, i, x, c))


@kernel
def consensus_weight_links(links, leader, beta_lead, beta_nb):
    """beta_v = beta1 b_i + beta2 sum_j a_ij (below eq. 36); beta_phi likewise (below eq. 64)."""
    n = leader.shape[0]
    out = np.empty(n)
    for i in range(n):
        out[i] = _weight_1(links, i, leader, beta_lead, beta_nb)
    return out


@kernel
def consensus_weight(adjacency, leader, beta_lead, beta_nb):
    """:func:`consensus_weight_links` from the (N, N) adjacency matrix."""
    return consensus_weight_links(graph_links(adjacency), leader, beta_lead, beta_nb)


@kernel
def consensus_error_links(x, x_d, links, leader, beta_lead, beta_nb):
    """Eq. (23) for speeds x (N,) and eq. (28) for attitudes x (N, 3):

        e_i = beta_lead b_i (x_i - x_d) + beta_nb sum_j a_ij (x_i - x_j)

    The paper writes beta1 (x_i - x_d) for every UAV, i.e. b_i = 1.
    """
    n = leader.shape[0]
    if x.ndim == 1:
        e = np.empty(n)
        for i in range(n):
            e[i] = _error_1(links, i, x, x_d, leader, beta_lead, beta_nb)
        return e
    m = x.shape[1]
    e2 = np.empty((n, m))
    for i in range(n):
        for c in range(m):
            e2[i, c] = _error_col(links, i, x, c, x_d[c], leader, beta_lead, beta_nb)
    return e2


@kernel
def consensus_error(x, x_d, adjacency, leader, beta_lead, beta_nb):
    """:func:`consensus_error_links` (eq. 23, 28) from the (N, N) adjacency matrix."""
    return consensus_error_links(x, x_d, graph_links(adjacency), leader, beta_lead, beta_nb)


@kernel
def _feedforward_term(lead, x_d_dot, nb, received_rate):
    """One entry of :func:`consensus_feedforward`: lead x_d_dot + nb sum_j a_ij x_j_dot."""
    return lead * x_d_dot + nb * received_rate


@kernel
def consensus_feedforward(x_d_dot, nb_rate_sum, leader, beta_lead, beta_nb):
    """The known part of e_dot besides beta x_i_dot (eq. 36, 64):

        e_i_dot = beta_i x_i_dot - [beta_lead b_i x_d_dot + beta_nb sum_j a_ij x_j_dot]

    returns the bracket. ``nb_rate_sum`` = sum_j a_ij x_j_dot as received.
    With b_i = 1 this is the paper's beta x_d_dot + beta2 sum_j a_ij e_j_dot.
    """
    n = nb_rate_sum.shape[0]
    if nb_rate_sum.ndim == 1:
        f = np.empty(n)
        for i in range(n):
            f[i] = _feedforward_term(beta_lead[i] * leader[i], x_d_dot, beta_nb[i], nb_rate_sum[i])
        return f
    m = nb_rate_sum.shape[1]
    f2 = np.empty((n, m))
    for i in range(n):
        lead = beta_lead[i] * leader[i]
        for c in range(m):
            f2[i, c] = _feedforward_term(lead, x_d_dot[c], beta_nb[i], nb_rate_sum[i, c])
    return f2


# ---------------------------------------------------------------- speed subsystem
@kernel
def _speed_model_1(ac: AircraftParams, u, v, w, phi, theta, psi, speed, alpha, beta):
    """speed_model for one UAV: (gain_T, drift). R1^T g needs only roll and pitch, and
    R3^T comes from the body velocity (ptetc_fdm.aircraft.model._r3t_from_velocity)."""
    g0, g1, g2 = _gravity_body(np.cos(phi), np.sin(phi), np.cos(theta), np.sin(theta), ac.g)
    f0, f1, f2 = _aero_force_r3t(ac, speed, alpha, beta,
                                 _r3t_from_velocity(u, v, w, speed, alpha, beta))
    drift = (u * (g0 + f0 / ac.m) + v * (g1 + f1 / ac.m) + w * (g2 + f2 / ac.m)) / speed
    return u / (ac.m * speed), drift


@kernel
def speed_model(ac: AircraftParams, vel, att, speed, alpha, beta):
    """Eq. (9) without the unknown terms: V_dot = gain_T Tx + drift with
    gain_T = u / (m V) and drift = (v^T / V)(R1^T g + F0 / m). Returns (gain_T, drift), (N,) each."""
    n = vel.shape[0]
    gain, drift = np.empty(n), np.empty(n)
    for i in range(n):
        gain[i], drift[i] = _speed_model_1(ac, vel[i, 0], vel[i, 1], vel[i, 2], att[i, 0],
                                           att[i, 1], att[i, 2], speed[i], alpha[i], beta[i])
    return gain, drift


@kernel
def speed_drift_fv(p_v, q_v, beta_v, drift, feedforward):
    """f_v of eq. (34) (and 38): p beta_v (v^T/V)(R1^T g + F0/m) - p [known e_dot part] + q.

    ``feedforward`` is :func:`consensus_feedforward` of the speeds; with b_i = 1 it is
    beta_v V_d_dot + beta2 sum_j a_ij e_vj_dot, the paper's f_v.
    """
    return p_v * beta_v * drift - p_v * feedforward + q_v


@kernel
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
    law multiplies u1 by 1 + a1). Elementwise (numbers or arrays).
    """
    pb2 = (p * beta_v) ** 2
    y = 0.5 * phi * phi * pb2 * lam_v * hh
    fb = capped_feedback(pt_feedback(phi, k11, k12, mu, tc, 1.0), phi, cap_rate / (1.0 + a1))
    return (fb
            + 0.5 * phi * pb2 * lam_v * hh * np.tanh(y / varsigma)
            + 0.5 * phi * pb2
            + np.tanh(phi / varsigma) * p * beta_v * np.abs(u_body) * a2 / (mass * speed * (1.0 - a1))
            + f_v)


@kernel
def thrust_law(u1, p, beta_v, speed, u_body, mass, a1):
    """Eq. (33): Tx = -(1 + a1) m V u1 / (p beta_v u), so that p beta_v u Tx / (m V) = -(1 + a1) u1."""
    return -(1.0 + a1) * mass * speed * u1 / (p * beta_v * u_body)


@kernel
def lambda_v_rate(phi, p, beta_v, hh, lam_v, gamma_v, chi_v):
    """Eq. (35): lambda_hat_v_dot = gamma_v Phi^2 p^2 beta^2 h^T h / 2 - chi_v lambda_hat_v."""
    return 0.5 * gamma_v * phi * phi * (p * beta_v) ** 2 * hh - chi_v * lam_v


# ---------------------------------------------------------------- attitude subsystem
@kernel
def _xi_bracket(phi, p, q, beta_phi, feedforward, k21, k22, mu, tc, c_b, cap_rate):
    """One axis of P^-1 [...] in eq. (65) (numbers)."""
    fb = capped_feedback(pt_feedback(phi, k21, k22, mu, tc, c_b), phi, cap_rate)
    return (-fb + p * feedforward - q) / (p * beta_phi)


@kernel
def _virtual_control_1(phi, p, q, beta_phi, r2, feedforward, k21, k22, mu, tc, c_b, cap_rate):
    """virtual_control for one UAV: phi, p, q, feedforward, k21, k22 3-tuples, r2 a 9-tuple,
    c_b = :func:`lemma2_factor` (mu)."""
    y0 = _xi_bracket(phi[0], p[0], q[0], beta_phi, feedforward[0], k21[0], k22[0], mu, tc, c_b, cap_rate)
    y1 = _xi_bracket(phi[1], p[1], q[1], beta_phi, feedforward[1], k21[1], k22[1], mu, tc, c_b, cap_rate)
    y2 = _xi_bracket(phi[2], p[2], q[2], beta_phi, feedforward[2], k21[2], k22[2], mu, tc, c_b, cap_rate)
    return _mv(r2, y0, y1, y2)


@kernel
def virtual_control(phi, p, q, beta_phi, r2, feedforward, k21, k22, mu, tc, cap_rate):
    """Eq. (65), with the 3^(mu/2) factor of Lemma 2:

        xi = (P R2^-1)^-1 [ -pi/(mu Tc)(k21 sig^(1-mu)(Phi) + 3^(mu/2) k22 sig^(1+mu)(Phi))
                            + p [known e_dot part] - q ],        P = diag(p beta_phi)

    (P R2^-1)^-1 = R2 P^-1. ``feedforward`` = :func:`consensus_feedforward` of the
    attitudes; with b_i = 1 it is beta_phi phi_d_dot + beta4 sum_j a_ij e_phij_dot.
    All (N, 3); r2 is R2 (N, 3, 3). The feedback is capped by :func:`capped_feedback`.
    """
    n = phi.shape[0]
    xi = np.empty((n, 3))
    c_b = lemma2_factor(mu)
    for i in range(n):
        xi[i, 0], xi[i, 1], xi[i, 2] = _virtual_control_1(
            _row3(phi, i), _row3(p, i), _row3(q, i), beta_phi[i], _row9(r2, i),
            _row3(feedforward, i), _row3(k21, i), _row3(k22, i), mu, tc, c_b, cap_rate)
    return xi


@kernel
def _rate_drift_1(ac: AircraftParams, j0, j0_inv, speed, alpha, beta, w0, w1, w2):
    """rate_drift for one UAV (j0, j0_inv 9-tuples)."""
    jw0, jw1, jw2 = _mv(j0, w0, w1, w2)
    c0, c1, c2 = _cross(w0, w1, w2, jw0, jw1, jw2)
    a0, a1, a2 = _aero_moment(ac, speed, alpha, beta, w0, w1, w2)
    return _mv(j0_inv, -c0 + a0, -c1 + a1, -c2 + a2)


@kernel
def rate_drift(ac: AircraftParams, j0, j0_inv, speed, alpha, beta, w):
    """The known rate dynamics f_w = J0^-1 ((J0 w) x w + N0) of eq. (61), (N, 3)."""
    n = w.shape[0]
    out = np.empty((n, 3))
    jt, jit = _mat9(j0), _mat9(j0_inv)
    for i in range(n):
        out[i, 0], out[i, 1], out[i, 2] = _rate_drift_1(ac, jt, jit, speed[i], alpha[i], beta[i],
                                                        w[i, 0], w[i, 1], w[i, 2])
    return out


@kernel
def _u2_axis(e, k31, k32, mu, tc, c_b, kl, ts, f_w, bas, cross, w_d_dot, varsigma, cross_term,
             cap_rate):
    """One axis of eq. (61)."""
    fb = capped_feedback(pt_feedback(e, k31, k32, mu, tc, c_b), e, cap_rate)
    return (fb + 0.5 * kl * ts + f_w + 0.5 * e + np.tanh(e / varsigma) * bas
            + cross_term * cross - w_d_dot)


@kernel
def _rate_u2_1(e_w, k31, k32, mu, tc, c_b, K_w, lam_w, varsigma, f_w, b_abs_sigma, p_phi,
               beta_phi, r2_inv, phi_phi, w_d_dot, cross_term, cap_rate):
    """rate_u2 for one UAV: 3-tuples (r2_inv a 9-tuple), beta_phi a number,
    c_b = :func:`lemma2_factor` (mu)."""
    kl0, kl1, kl2 = K_w[0] * lam_w[0], K_w[1] * lam_w[1], K_w[2] * lam_w[2]
    ts = np.tanh((e_w[0] * kl0 + e_w[1] * kl1 + e_w[2] * kl2) / (2.0 * varsigma))
    x0, x1, x2 = _mtv(r2_inv, p_phi[0] * beta_phi * phi_phi[0], p_phi[1] * beta_phi * phi_phi[1],
                      p_phi[2] * beta_phi * phi_phi[2])
    return (_u2_axis(e_w[0], k31[0], k32[0], mu, tc, c_b, kl0, ts, f_w[0], b_abs_sigma[0], x0,
                     w_d_dot[0], varsigma, cross_term, cap_rate),
            _u2_axis(e_w[1], k31[1], k32[1], mu, tc, c_b, kl1, ts, f_w[1], b_abs_sigma[1], x1,
                     w_d_dot[1], varsigma, cross_term, cap_rate),
            _u2_axis(e_w[2], k31[2], k32[2], mu, tc, c_b, kl2, ts, f_w[2], b_abs_sigma[2], x2,
                     w_d_dot[2], varsigma, cross_term, cap_rate))


@kernel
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
    n = e_w.shape[0]
    u2 = np.empty((n, 3))
    c_b = lemma2_factor(mu)
    for i in range(n):
        u2[i, 0], u2[i, 1], u2[i, 2] = _rate_u2_1(
            _row3(e_w, i), _row3(k31, i), _row3(k32, i), mu, tc, c_b, _row3(K_w, i), _row3(lam_w, i),
            varsigma, _row3(f_w, i), _row3(b_abs_sigma, i), _row3(p_phi, i), beta_phi[i],
            _row9(r2_inv, i), _row3(phi_phi, i), _row3(w_d_dot, i), cross_term, cap_rate)
    return u2


@kernel
def _surface_paper_1(b, e_w, u2, g_hat, iota):
    """surface_paper for one UAV (b a 9-tuple): (delta0, delta1, delta2, s)."""
    s = e_w[0] * u2[0] + e_w[1] * u2[1] + e_w[2] * u2[2]
    ee = e_w[0] * e_w[0] + e_w[1] * e_w[1] + e_w[2] * e_w[2]
    gs2 = (g_hat * s) ** 2
    scale = gs2 / (ee * np.sqrt(gs2 + iota * iota)) if ee > 0.0 else 0.0
    t0, t1, t2 = _mtv(b, e_w[0], e_w[1], e_w[2])
    return -t0 * scale, -t1 * scale, -t2 * scale, s


@kernel
def surface_paper(b_mat, e_w, u2, g_hat, iota):
    """Eq. (60) as read in paper-notes section 5 (makes the paper's step 76 hold):

        delta = -B^T e_w g^2 s^2 / (|e_w|^2 sqrt(g^2 s^2 + iota^2)),  s = e_w^T u2

    and 0 where e_w = 0. Returns (delta (N, 3), s (N,)).
    """
    n = e_w.shape[0]
    delta = np.empty((n, 3))
    s_out = np.empty(n)
    for i in range(n):
        delta[i, 0], delta[i, 1], delta[i, 2], s_out[i] = _surface_paper_1(
            _row9(b_mat, i), _row3(e_w, i), _row3(u2, i), g_hat[i], iota)
    return delta, s_out


@kernel
def _surface_ce_1(b, u2):
    """surface_ce for one UAV (b a 9-tuple)."""
    d0, d1, d2 = _mv(_inv3_t(b), u2[0], u2[1], u2[2])
    return -d0, -d1, -d2


@kernel
def surface_ce(b_mat, u2):
    """Certainty equivalence (the alternative of paper-notes section 5): delta = -B^-1 u2."""
    n = u2.shape[0]
    delta = np.empty((n, 3))
    for i in range(n):
        delta[i, 0], delta[i, 1], delta[i, 2] = _surface_ce_1(_row9(b_mat, i), _row3(u2, i))
    return delta


@kernel
def lambda_w_rate(e_w, K_w, lam_w, gamma_w, chi_w1):
    """Eq. (62), per axis: lambda_hat_wj_dot = gamma_wj e_wj K_wj / 2 - chi_w1j lambda_hat_wj."""
    return 0.5 * gamma_w * e_w * K_w - chi_w1 * lam_w


@kernel
def g_hat_rate(s, g_hat, eta_w, chi_w2, chi_w3, mu):
    """Eq. (63): g_hat_dot = eta_w |e_w^T u2| - chi_w2 g_hat - chi_w3 g_hat^(1+mu)."""
    return eta_w * np.abs(s) - chi_w2 * g_hat - chi_w3 * sig(g_hat, 1.0 + mu)


# ---------------------------------------------------------------- neighbour information
@kernel
def neighbour_packet(ac: AircraftParams, obs, held_thrust, mode, prev_V, prev_att, dt, first):
    """What each UAV broadcasts about itself: (V (N,), V_dot (N,), att (N, 3), att_dot (N, 3)).

    NEIGHBOUR_MODEL: V_dot from its own measured state and the thrust its actuator
    holds (eq. 9 without the unknown terms), att_dot = R2^-1 w (exact, eq. 1).
    NEIGHBOUR_FD: one-step-old finite differences of V and att.
    NEIGHBOUR_NONE: the values are not used (see :func:`neighbour_rate_sums`).
    """
    gain_t, drift = speed_model(ac, obs[:, 3:6], obs[:, 6:9], obs[:, 12], obs[:, 13], obs[:, 14])
    return packet_from_model(obs, held_thrust, mode, prev_V, prev_att, dt, first, gain_t, drift)


@kernel(inline=True)
def _packet_1(obs, i, held_thrust, mode, prev_V, prev_att, dt, first, gain_t, drift):
    """UAV i's packet: (V, V_dot, att (3-tuple), att_dot (3-tuple))."""
    if mode == NEIGHBOUR_FD:
        if first:
            return obs[i, 12], 0.0, (obs[i, 6], obs[i, 7], obs[i, 8]), (0.0, 0.0, 0.0)
        return (obs[i, 12], (obs[i, 12] - prev_V[i]) / dt, (obs[i, 6], obs[i, 7], obs[i, 8]),
                ((obs[i, 6] - prev_att[i, 0]) / dt, (obs[i, 7] - prev_att[i, 1]) / dt,
                 (obs[i, 8] - prev_att[i, 2]) / dt))
    return (obs[i, 12], gain_t * held_thrust[i] + drift, (obs[i, 6], obs[i, 7], obs[i, 8]),
            _mv(_r2_inv(obs[i, 6], obs[i, 7]), obs[i, 9], obs[i, 10], obs[i, 11]))


@kernel
def packet_from_model(obs, held_thrust, mode, prev_V, prev_att, dt, first, gain_t, drift):
    """:func:`neighbour_packet` given each UAV's speed model (gain_T, drift) of eq. (9)
    (:func:`speed_model`), which the speed law needs as well."""
    n = obs.shape[0]
    speed, v_dot, att, att_dot = np.empty(n), np.empty(n), np.empty((n, 3)), np.empty((n, 3))
    for i in range(n):
        speed[i], v_dot[i], a, ad = _packet_1(obs, i, held_thrust, mode, prev_V, prev_att, dt,
                                              first, gain_t[i], drift[i])
        for j in range(3):
            att[i, j] = a[j]
            att_dot[i, j] = ad[j]
    return speed, v_dot, att, att_dot


@kernel(inline=True)
def _rate_sums_1(links, i, mode, v_dot, att_dot, V_d_dot, att_d_dot):
    """neighbour_rate_sums for UAV i: (V sum, att sums 0, 1, 2)."""
    if mode == NEIGHBOUR_NONE:
        deg = _degree(links, i)
        return deg * V_d_dot, deg * att_d_dot[0], deg * att_d_dot[1], deg * att_d_dot[2]
    return (_received(links, i, v_dot), _received_col(links, i, att_dot, 0),
            _received_col(links, i, att_dot, 1), _received_col(links, i, att_dot, 2))


@kernel
def neighbour_rate_sums_links(links, mode, v_dot, att_dot, V_d_dot, att_d_dot):
    """sum_j a_ij V_j_dot (N,) and sum_j a_ij phi_j_dot (N, 3) as received.

    NEIGHBOUR_NONE takes e_j_dot = 0, i.e. V_j_dot = V_d_dot, phi_j_dot = phi_d_dot.
    """
    n = v_dot.shape[0]
    vs, atts = np.empty(n), np.empty((n, 3))
    for i in range(n):
        vs[i], atts[i, 0], atts[i, 1], atts[i, 2] = _rate_sums_1(links, i, mode, v_dot, att_dot,
                                                                 V_d_dot, att_d_dot)
    return vs, atts


@kernel
def neighbour_rate_sums(adjacency, mode, v_dot, att_dot, V_d_dot, att_d_dot):
    """:func:`neighbour_rate_sums_links` from the (N, N) adjacency matrix."""
    return neighbour_rate_sums_links(graph_links(adjacency), mode, v_dot, att_dot, V_d_dot,
                                     att_d_dot)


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
@kernel
def control_step(obs, held_thrust, held_surf, dt, ac, j0, j0_inv, links, leader,
                 g: Gains, c: LawConstants, th: Thresholds, opt: LawOptions, net_v, net_w,
                 V_d, V_d_dot, att_d, att_d_dot, m1, m2, m1_dot, m2_dot,
                 st: ControllerState, signals, margins):
    """One step of the whole law for all UAVs: returns (Tx (N,), delta (N, 3)).

    obs (N, 15) is the plant observation; held_* the values the actuators hold;
    links the graph (:func:`graph_links`), net_v and net_w the speed and rate
    networks (:func:`ptetc_fdm.control.rbf.net_arrays`); V_d, V_d_dot scalars and
    att_d, att_d_dot (3,) the reference at this time; m1..m2_dot (N, 4) the error
    bands at this time. The controller state st is advanced by one explicit-Euler
    step of dt (eq. 35, 62, 63, 66). Writes the per-step signals (N, N_SIGNALS) and
    the error-band margins (N, 4) (min(e + m1, m2 - e): > 0 inside; where <= 0 the
    outputs are meaningless and the caller must stop).

    The neighbour packets are formed for all UAVs first (the consensus errors need
    them); then each UAV's law runs through the equation functions above in their
    one-UAV form (numbers and tuples), which allocates nothing.
    """
    n = obs.shape[0]
    first = st.steps[0] == 0
    cap_rate = opt.gain_cap / dt
    mu, tc, vs = c.mu, c.Tc, c.varsigma
    c_b = lemma2_factor(mu)
    jt, jit = _mat9(j0), _mat9(j0_inv)
    sigma_max = th.a4 / (1.0 - th.a3)
    z_v, z_w = obs[:, 12:15], obs[:, 9:12]

    # Each UAV's speed model (eq. 9) and what it can send about itself (one pass: the
    # neighbours' packets must all be there before the consensus errors).
    drift = np.empty(n)
    v_nb, vdot_nb, att_nb, attdot_nb = np.empty(n), np.empty(n), np.empty((n, 3)), np.empty((n, 3))
    trig = np.empty((n, 4))                      # cos, sin of roll, pitch (for R2, R2^-1)
    for i in range(n):
        cf, sf, ct, sth = np.cos(obs[i, 6]), np.sin(obs[i, 6]), np.cos(obs[i, 7]), np.sin(obs[i, 7])
        trig[i, 0], trig[i, 1], trig[i, 2], trig[i, 3] = cf, sf, ct, sth
        gain_i, drift[i] = _speed_model_1(ac, obs[i, 3], obs[i, 4], obs[i, 5], obs[i, 6],
                                          obs[i, 7], obs[i, 8], obs[i, 12], obs[i, 13], obs[i, 14])
        v_nb[i], vdot_nb[i], a, ad = _packet_1(obs, i, held_thrust, opt.neighbour, st.prev_V,
                                               st.prev_att, dt, first, gain_i, drift[i])
        for j in range(3):
            att_nb[i, j] = a[j]
            attdot_nb[i, j] = ad[j]

    # What involves the graph or the networks, for all UAVs at once (batched calls: a
    # helper taking arrays inside the per-UAV loop would cost atomic reference counts).
    beta_v_all = consensus_weight_links(links, leader, g.beta1, g.beta2)
    beta_phi_all = consensus_weight_links(links, leader, g.beta3, g.beta4)
    e_v_all = consensus_error_links(v_nb, V_d, links, leader, g.beta1, g.beta2)
    e_a_all = consensus_error_links(att_nb, att_d, links, leader, g.beta3, g.beta4)
    vdot_sums, att_sums = neighbour_rate_sums_links(links, opt.neighbour, vdot_nb, attdot_nb,
                                                    V_d_dot, att_d_dot)
    hh_v_all, hh_w_all = net_energy(z_v, net_v), net_energy(z_w, net_w)

    thrust = np.empty(n)
    delta = np.empty((n, 3))
    for i in range(n):
        speed, alpha, beta = obs[i, 12], obs[i, 13], obs[i, 14]
        vdot_sum, as0, as1, as2 = vdot_sums[i], att_sums[i, 0], att_sums[i, 1], att_sums[i, 2]

        # ---- speed: eq. (23)-(26), (33)-(35)
        beta_v = beta_v_all[i]
        e_v = e_v_all[i]
        phi_v, p_v, q_v = transition(e_v, m1[i, 0], m2[i, 0], m1_dot[i, 0], m2_dot[i, 0])
        ff_v = _feedforward_term(g.beta1[i] * leader[i], V_d_dot, g.beta2[i], vdot_sum)
        f_v = speed_drift_fv(p_v, q_v, beta_v, drift[i], ff_v)
        hh_v = hh_v_all[i]
        lam_v = st.lam_v[i]
        u1 = velocity_u1(phi_v, p_v, beta_v, lam_v, hh_v, speed, obs[i, 3], ac.m, f_v,
                         g.k11[i], g.k12[i], mu, tc, vs, th.a1, th.a2, cap_rate)
        thrust[i] = thrust_law(u1, p_v, beta_v, speed, obs[i, 3], ac.m, th.a1)

        # ---- attitude: eq. (28)-(29), (64)-(66)
        beta_phi = beta_phi_all[i]
        lead_a = g.beta3[i] * leader[i]
        e_a = (e_a_all[i, 0], e_a_all[i, 1], e_a_all[i, 2])
        t0 = transition(e_a[0], m1[i, 1], m2[i, 1], m1_dot[i, 1], m2_dot[i, 1])
        t1 = transition(e_a[1], m1[i, 2], m2[i, 2], m1_dot[i, 2], m2_dot[i, 2])
        t2 = transition(e_a[2], m1[i, 3], m2[i, 3], m1_dot[i, 3], m2_dot[i, 3])
        phi_a, p_a, q_a = (t0[0], t1[0], t2[0]), (t0[1], t1[1], t2[1]), (t0[2], t1[2], t2[2])
        ff_a = (_feedforward_term(lead_a, att_d_dot[0], g.beta4[i], as0),
                _feedforward_term(lead_a, att_d_dot[1], g.beta4[i], as1),
                _feedforward_term(lead_a, att_d_dot[2], g.beta4[i], as2))
        r2_inv = _r2_inv_cs(trig[i, 0], trig[i, 1], trig[i, 2], trig[i, 3])
        r2 = _r2_cs(trig[i, 0], trig[i, 1], trig[i, 2], trig[i, 3])
        xi = _virtual_control_1(phi_a, p_a, q_a, beta_phi, r2, ff_a,
                                _row3(g.k21, i), _row3(g.k22, i), mu, tc, c_b, cap_rate)
        if first:
            for j in range(3):
                st.w_d[i, j] = xi[j] if opt.filter_init == FILTER_INIT_XI else obs[i, 9 + j]
        w_d = _row3(st.w_d, i)
        w_d_dot = (filter_rate(xi[0], w_d[0], mu, c.Tf), filter_rate(xi[1], w_d[1], mu, c.Tf),
                   filter_rate(xi[2], w_d[2], mu, c.Tf))

        # ---- rates: eq. (59)-(63)
        e_w = (obs[i, 9] - w_d[0], obs[i, 10] - w_d[1], obs[i, 11] - w_d[2])
        hh_w = hh_w_all[i]
        k_w = (e_w[0] * hh_w, e_w[1] * hh_w, e_w[2] * hh_w)
        f_w = _rate_drift_1(ac, jt, jit, speed, alpha, beta, obs[i, 9], obs[i, 10], obs[i, 11])
        b = _mm_t(jit, _control_matrix(ac, speed))
        bas = ((np.abs(b[0]) + np.abs(b[1]) + np.abs(b[2])) * sigma_max,
               (np.abs(b[3]) + np.abs(b[4]) + np.abs(b[5])) * sigma_max,
               (np.abs(b[6]) + np.abs(b[7]) + np.abs(b[8])) * sigma_max)
        lam_w = _row3(st.lam_w, i)
        u2 = _rate_u2_1(e_w, _row3(g.k31, i), _row3(g.k32, i), mu, tc, c_b, k_w, lam_w, vs, f_w, bas,
                        p_a, beta_phi, r2_inv, phi_a, w_d_dot, opt.cross_term, cap_rate)
        s_w = e_w[0] * u2[0] + e_w[1] * u2[1] + e_w[2] * u2[2]
        g_hat = st.g_hat[i]
        if opt.surface_law == SURFACE_CE:
            dl = _surface_ce_1(b, u2)
        else:
            d0, d1, d2, s_w = _surface_paper_1(b, e_w, u2, g_hat, c.iota)
            dl = (d0, d1, d2)

        # ---- logging, then advance the law's states (explicit Euler)
        signals[i, 0] = e_v
        signals[i, 1] = phi_v
        signals[i, 2] = p_v
        signals[i, 3] = u1
        signals[i, 4] = thrust[i]
        signals[i, 5] = lam_v
        signals[i, 6] = vdot_nb[i]
        margins[i, 0] = band_margin(e_v, m1[i, 0], m2[i, 0])
        for j in range(3):
            delta[i, j] = dl[j]
            signals[i, 7 + j] = e_a[j]
            signals[i, 10 + j] = phi_a[j]
            signals[i, 13 + j] = xi[j]
            signals[i, 16 + j] = w_d[j]
            signals[i, 19 + j] = e_w[j]
            signals[i, 22 + j] = u2[j]
            signals[i, 25 + j] = dl[j]
            signals[i, 28 + j] = lam_w[j]
            margins[i, 1 + j] = band_margin(e_a[j], m1[i, 1 + j], m2[i, 1 + j])
            st.lam_w[i, j] = lam_w[j] + dt * lambda_w_rate(e_w[j], k_w[j], lam_w[j],
                                                           g.gamma_w[i, j], g.chi_w1[i, j])
            st.w_d[i, j] = w_d[j] + dt * w_d_dot[j]
            st.prev_att[i, j] = obs[i, 6 + j]
        signals[i, 31] = g_hat
        st.lam_v[i] = lam_v + dt * lambda_v_rate(phi_v, p_v, beta_v, hh_v, lam_v, g.gamma_v[i],
                                                 g.chi_v[i])
        st.g_hat[i] = np.maximum(g_hat + dt * g_hat_rate(s_w, g_hat, g.eta_w[i], g.chi_w2[i],
                                                         g.chi_w3[i], mu), 0.0)
        st.prev_V[i] = speed
    st.steps[0] += 1
    return thrust, delta


# The controller's data for kernel_step, packed into few arrays (every array argument
# of a compiled call from Python costs ~0.1-0.3 us to check and unbox, every step):
# par (float64) and ipar (int64) hold the constant items listed below, lay[item] =
# (offset, d0, d1, d2, d3) says where and with which shape; tab (K, 8 + 16 N) holds
# per grid step the reference (V_d, V_d_dot, att_d, att_d_dot) and the error bands
# m1, m2, m1_dot, m2_dot (N, 4 each); st the law's state, signals and margins.
_ITEMS = ("cf", "pa", "j0", "j0_inv", "leader", "link_w", "v_centres", "v_widths", "v_axes",
          "v_k", "w_centres", "w_widths", "w_axes", "w_k", "gain_s", "gain_v",
          "link_ptr", "link_j", "v_counts", "w_counts", "seg")
(_CF, _PA, _J0, _J0I, _LEAD, _LW, _VC, _VW, _VA, _VK, _WC, _WW, _WA, _WK, _GS, _GV,
 _LP, _LJ, _VN, _WN, _SEG) = range(len(_ITEMS))
_INT_ITEMS = frozenset(range(_LP, _SEG + 1))
#: Offsets in st of lam_v, lam_w, g_hat, w_d, prev_V, prev_att, signals, margins (times N).
_ST_SIZES = (1, 3, 1, 3, 1, 3, N_SIGNALS, 4)


@kernel(inline=True)
def _item1(buf, lay, j):
    return buf[lay[j, 0]:lay[j, 0] + lay[j, 1]]


@kernel(inline=True)
def _item2(buf, lay, j):
    return buf[lay[j, 0]:lay[j, 0] + lay[j, 1] * lay[j, 2]].reshape((lay[j, 1], lay[j, 2]))


@kernel(inline=True)
def _item3(buf, lay, j):
    size = lay[j, 1] * lay[j, 2] * lay[j, 3]
    return buf[lay[j, 0]:lay[j, 0] + size].reshape((lay[j, 1], lay[j, 2], lay[j, 3]))


@kernel(inline=True)
def _item4(buf, lay, j):
    size = lay[j, 1] * lay[j, 2] * lay[j, 3] * lay[j, 4]
    return buf[lay[j, 0]:lay[j, 0] + size].reshape((lay[j, 1], lay[j, 2], lay[j, 3], lay[j, 4]))


@kernel(inline=True)
def _state_views(st, n):
    """lam_v, lam_w, g_hat, w_d, prev_V, prev_att, signals, margins: views of st."""
    o1, o2, o3, o4 = n, 4 * n, 5 * n, 8 * n
    o5, o6, o7 = 9 * n, 12 * n, 12 * n + N_SIGNALS * n
    return (st[0:o1], st[o1:o2].reshape((n, 3)), st[o2:o3], st[o3:o4].reshape((n, 3)),
            st[o4:o5], st[o5:o6].reshape((n, 3)), st[o6:o7].reshape((n, N_SIGNALS)),
            st[o7:o7 + 4 * n].reshape((n, 4)))


@kernel
def kernel_step(k, obs, held_thrust, held_surf, par, ipar, lay, tab, st, steps):
    """:func:`control_step` for grid step k with the controller's data packed as
    :meth:`PTETCController.kernel_data` lays it out (what the closed loop's compiled
    core calls). Returns (Tx, delta, signals, margins)."""
    n = obs.shape[0]
    cf = _item1(par, lay, _CF)
    c = LawConstants(cf[1], cf[2], cf[3], cf[4], cf[5])
    th = Thresholds(cf[6], cf[7], cf[8], cf[9])
    opt = LawOptions(int(cf[10]), int(cf[11]), int(cf[12]), cf[13], cf[14])
    gs, gv = _item3(par, lay, _GS), _item4(par, lay, _GV)
    s = _item1(ipar, lay, _SEG)[k]
    g = Gains(gs[s, 0], gs[s, 1], gs[s, 2], gs[s, 3], gs[s, 4], gs[s, 5], gs[s, 6], gs[s, 7],
              gv[s, 0], gv[s, 1], gv[s, 2], gv[s, 3], gv[s, 4], gv[s, 5], gs[s, 8], gs[s, 9],
              gs[s, 10])
    links = (_item1(ipar, lay, _LP), _item1(ipar, lay, _LJ), _item1(par, lay, _LW))
    net_v = (_item2(par, lay, _VC), _item1(par, lay, _VW), _item2(par, lay, _VA),
             _item1(ipar, lay, _VN), _item1(par, lay, _VK))
    net_w = (_item2(par, lay, _WC), _item1(par, lay, _WW), _item2(par, lay, _WA),
             _item1(ipar, lay, _WN), _item1(par, lay, _WK))
    lam_v, lam_w, g_hat, w_d, prev_V, prev_att, signals, margins = _state_views(st, n)
    row = tab[k]
    b = 8 + 4 * n
    thrust, delta = control_step(
        obs, held_thrust, held_surf, cf[0], params_from_array(_item1(par, lay, _PA)),
        _item2(par, lay, _J0), _item2(par, lay, _J0I), links, _item1(par, lay, _LEAD), g, c, th,
        opt, net_v, net_w, row[0], row[1], row[2:5], row[5:8],
        row[8:b].reshape((n, 4)), row[b:b + 4 * n].reshape((n, 4)),
        row[b + 4 * n:b + 8 * n].reshape((n, 4)), row[b + 8 * n:b + 12 * n].reshape((n, 4)),
        ControllerState(lam_v, lam_w, g_hat, w_d, prev_V, prev_att, steps), signals, margins)
    return thrust, delta, signals, margins


def pack_items(items):
    """(par, ipar, lay) for {item index: array} (see _ITEMS)."""
    lay = np.zeros((len(_ITEMS), 5), dtype=np.int64)
    fl, il, fo, io = [], [], 0, 0
    for j in range(len(_ITEMS)):
        a = np.asarray(items[j], dtype=np.int64 if j in _INT_ITEMS else np.float64)
        lay[j, 1:1 + a.ndim] = a.shape
        if j in _INT_ITEMS:
            lay[j, 0] = io
            il.append(a.ravel())
            io += a.size
        else:
            lay[j, 0] = fo
            fl.append(a.ravel())
            fo += a.size
    return np.concatenate(fl), np.concatenate(il), lay


#: Scalar gains (columns of the gain_s table) and per-axis gains (gain_v), in Gains order.
_GAIN_S = ("beta1", "beta2", "beta3", "beta4", "k11", "k12", "gamma_v", "chi_v",
           "eta_w", "chi_w2", "chi_w3")
_GAIN_V = ("k21", "k22", "k31", "k32", "gamma_w", "chi_w1")


def gain_tables(schedule: GainSchedule):
    """The schedule's segments as arrays: scalars (S, 11, N) and per-axis (S, 6, N, 3)."""
    gs = np.ascontiguousarray([[np.asarray(getattr(seg, f), float) for f in _GAIN_S]
                               for seg in schedule.segments])
    gv = np.ascontiguousarray([[np.asarray(getattr(seg, f), float) for f in _GAIN_V]
                               for seg in schedule.segments])
    return gs, gv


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
        self.loop_gain = max(
            neighbour_loop_gain(self.graph.adjacency, self.graph.leader, seg.beta1, seg.beta2,
                                self.thresholds.a1) for seg in schedule.segments)
        if check_loop_gain and neighbour != "none" and self.loop_gain >= 1.0:
            raise ValueError(
                f"neighbour loop gain {self.loop_gain:.3f} >= 1: the speed law would amplify "
                "its neighbours' thrust steps (reduce beta2, a1, or use neighbour: none)")
        # The same parameters packed for the compiled per-step call (kernel_step).
        n, k_grid = self.n_uav, refs.V_d.shape[0]
        c, th, o = constants, self.thresholds, self.options
        cf = np.array([self.dt, c.mu, c.Tc, c.Tf, c.varsigma, c.iota, th.a1, th.a2, th.a3,
                       th.a4, o.surface_law, o.neighbour, o.filter_init, o.cross_term,
                       o.gain_cap], dtype=np.float64)
        links = graph_links(np.ascontiguousarray(self.graph.adjacency))
        net_v, net_w = net_arrays(rbf_v), net_arrays(rbf_w)
        gs, gv = gain_tables(schedule)
        self._par, self._ipar, self._lay = pack_items({
            _CF: cf, _PA: params_array(aircraft), _J0: self.j0, _J0I: self.j0_inv,
            _LEAD: self.graph.leader, _LW: links[2], _VC: net_v[0], _VW: net_v[1],
            _VA: net_v[2], _VK: net_v[4], _WC: net_w[0], _WW: net_w[1], _WA: net_w[2],
            _WK: net_w[4], _GS: gs, _GV: gv,
            _LP: links[0], _LJ: links[1], _VN: net_v[3], _WN: net_w[3],
            _SEG: np.zeros(k_grid, dtype=np.int64)})
        o_seg = self._lay[_SEG, 0]
        self._segs = self._ipar[o_seg:o_seg + k_grid]           # a view: gain segment per step
        self._tab = np.empty((k_grid, 8 + 16 * n))
        self._tab[:, 0], self._tab[:, 1] = refs.V_d, refs.V_d_dot
        self._tab[:, 2:5], self._tab[:, 5:8] = refs.att_d, refs.att_d_dot
        for q, arr in enumerate(error_bands):
            self._tab[:, 8 + 4 * n * q:8 + 4 * n * (q + 1)] = np.asarray(arr).reshape(k_grid, 4 * n)
        self._st = np.zeros(sum(_ST_SIZES) * n)
        self._steps = np.zeros(1, dtype=np.int64)
        self._views = getattr(_state_views, "py_func", _state_views)(self._st, n)
        self.signals, self.margins = self._views[6], self._views[7]
        self.reset()

    def reset(self):
        lam_v0, lam_w0, g_hat0 = self.init
        lam_v, lam_w, g_hat, w_d, prev_V, prev_att = self._views[:6]
        lam_v[:], lam_w[:], g_hat[:] = float(lam_v0), float(lam_w0), float(g_hat0)
        w_d[:], prev_V[:], prev_att[:] = 0.0, 0.0, 0.0
        self._steps[0] = 0
        self.state = ControllerState(lam_v, lam_w, g_hat, w_d, prev_V, prev_att, self._steps)
        self._seg = 0
        self._gains = self.schedule.segments[0]

    def gains_at(self, t: float) -> Gains:
        """Gains in force at t (advances monotonically through the schedule)."""
        starts = self.schedule.starts
        while self._seg + 1 < len(starts) and t > starts[self._seg + 1]:
            self._seg += 1
            self._gains = self.schedule.segments[self._seg]
        return self._gains

    def kernel_data(self, grid=None) -> tuple:
        """What :func:`kernel_step` takes after (k, obs, held_thrust, held_surf): the packed
        parameters (par, ipar, lay), the reference and error bands per grid step (tab), the
        law's state with its signals and margins (st; ``state``, ``signals`` and ``margins``
        are views of it) and the step count. With ``grid`` (the run's times) the gain
        segment of every step is filled in for a whole run."""
        if grid is not None:
            grid = np.asarray(grid, dtype=float)[:self._segs.shape[0]]
            self._segs[:grid.shape[0]] = np.maximum(self.schedule.schedule_indices(grid), 0)
        return self._par, self._ipar, self._lay, self._tab, self._st, self._steps

    def compute(self, k: int, t: float, obs, held_thrust, held_surf):
        """Commands (Tx (N,), delta (N, 3)) for grid step k at time t; updates
        ``signals`` and ``margins`` and advances the law's states."""
        self.gains_at(t)
        self._segs[k] = self._seg
        thrust, delta, _, _ = kernel_step(k, obs, held_thrust, held_surf, *self.kernel_data())
        return thrust, delta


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
