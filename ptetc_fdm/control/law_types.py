"""Constants and containers shared by the parts of the law (Section 3.2): option codes,
the per-step signal names, the graph, references, bands, thresholds, options and state."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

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
