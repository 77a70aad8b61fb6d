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

import numpy as np

from ptetc_fdm.aircraft.model import (
    _control_matrix,
    _mat9,
    _r2_cs,
    _r2_inv_cs,
    inertia,
    params_array,
    params_from_array,
)
from ptetc_fdm.aircraft.params import AircraftParams
from ptetc_fdm.control.attitude import (
    _rate_drift_1,
    _rate_u2_1,
    _surface_ce_1,
    _surface_paper_1,
    _virtual_control_1,
    g_hat_rate,
    lambda_w_rate,
)
from ptetc_fdm.control.error_bands import error_bands
from ptetc_fdm.control.feedback import lemma2_factor
from ptetc_fdm.control.filters import filter_rate
from ptetc_fdm.control.gains import Gains, GainSchedule, LawConstants
from ptetc_fdm.control.graph import (
    _feedforward_term,
    consensus_error_links,
    consensus_weight_links,
    graph_links,
)
from ptetc_fdm.control.law_types import (
    BAND_MAPPING_NETWORK,
    FILTER_INIT_XI,
    FILTER_INITS,
    N_SIGNALS,
    NEIGHBOUR_MODES,
    SURFACE_CE,
    SURFACE_LAWS,
    ControllerState,
    ErrorBands,
    Graph,
    LawOptions,
    ReferenceSamples,
    StateBands,
    Thresholds,
)
from ptetc_fdm.control.linalg import _mm_t, _row3
from ptetc_fdm.control.neighbours import _packet_1, neighbour_loop_gain, neighbour_rate_sums_links, received_packets
from ptetc_fdm.control.rbf import RBFNet, net_arrays, net_energy
from ptetc_fdm.control.transform import band_margin, transition
from ptetc_fdm.control.velocity import _speed_model_1, lambda_v_rate, speed_drift_fv, thrust_law, velocity_u1
from ptetc_fdm.jit import as_python, kernel

# ---------------------------------------------------------------- the per-step kernel
@kernel
def control_step(obs, held_thrust, held_surf, dt, ac, j0, j0_inv, links, leader,
                 g: Gains, c: LawConstants, th: Thresholds, opt: LawOptions, net_v, net_w,
                 V_d, V_d_dot, att_d, att_d_dot, m1, m2, m1_dot, m2_dot,
                 st: ControllerState, signals, margins, comp_w, nb=None, nb_row=0):
    """One step of the whole law for all UAVs: returns (Tx (N,), delta (N, 3)).

    obs (N, 15) is the plant observation; held_* the values the actuators hold;
    links the graph (:func:`graph_links`), net_v and net_w the speed and rate
    networks (:func:`ptetc_fdm.control.rbf.net_arrays`); V_d, V_d_dot scalars and
    att_d, att_d_dot (3,) the reference at this time; m1..m2_dot (N, 4) the error
    bands at this time. The controller state st is advanced by one explicit-Euler
    step of dt (eq. 35, 62, 63, 66). Writes the per-step signals (N, N_SIGNALS) and
    the error-band margins (N, 4) (min(e + m1, m2 - e): > 0 inside; where <= 0 the
    outputs are meaningless and the caller must stop). comp_w (N, 3) is subtracted from
    the rate errors (the compensating signal of a command filter,
    :mod:`ptetc_fdm.control.command_filter`; zero without one).

    The neighbour packets are formed for all UAVs first (the consensus errors need
    them); then each UAV's law runs through the equation functions above in their
    one-UAV form (numbers and tuples), which allocates nothing. With ``nb`` (rx, hist,
    arrive (B, L), idx_ext: the broadcast network, :func:`received_packets`; this step's
    arrivals are row nb_row) a UAV uses the last packet each link delivered instead of
    its neighbours' packets of this step.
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
    if nb is not None:
        v_nb, vdot_nb, att_nb, attdot_nb, links = received_packets(
            nb[0], nb[1], nb[2][nb_row], nb[3], links, st.steps[0], v_nb, vdot_nb, att_nb, attdot_nb)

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
        e_w = (obs[i, 9] - w_d[0] - comp_w[i, 0], obs[i, 10] - w_d[1] - comp_w[i, 1],
               obs[i, 11] - w_d[2] - comp_w[i, 2])
        hh_w = hh_w_all[i]
        k_w = (e_w[0] * hh_w, e_w[1] * hh_w, e_w[2] * hh_w)
        f_w = _rate_drift_1(ac, jt, jit, speed, alpha, beta, obs[i, 9], obs[i, 10], obs[i, 11])
        b = _mm_t(jit, _control_matrix(ac, speed))
        bas = ((np.abs(b[0]) + np.abs(b[1]) + np.abs(b[2])) * sigma_max,
               (np.abs(b[3]) + np.abs(b[4]) + np.abs(b[5])) * sigma_max,
               (np.abs(b[6]) + np.abs(b[7]) + np.abs(b[8])) * sigma_max)
        lam_w = _row3(st.lam_w, i)
        u2 = _rate_u2_1(e_w, _row3(g.k31, i), _row3(g.k32, i), mu, tc, c_b, k_w, lam_w, vs, f_w, bas,
                        p_a, beta_phi, r2_inv, phi_a, w_d_dot, opt.cross_term, cap_rate,
                        opt.cross_limit)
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
          "link_ptr", "link_j", "v_counts", "w_counts", "seg", "topo")
(_CF, _PA, _J0, _J0I, _LEAD, _LW, _VC, _VW, _VA, _VK, _WC, _WW, _WA, _WK, _GS, _GV,
 _LP, _LJ, _VN, _WN, _SEG, _TOPO) = range(len(_ITEMS))
_INT_ITEMS = frozenset(range(_LP, _TOPO + 1))
# leader (T, N) and link_w (T, L) hold one row per topology (T = 1 unless the graph
# switches in time: the links are those of the union of the graphs), topo (K,) the
# topology of each step, as seg the gain segment.
#: Offsets in st of lam_v, lam_w, g_hat, w_d, prev_V, prev_att, signals, margins, comp_w (times N).
_ST_SIZES = (1, 3, 1, 3, 1, 3, N_SIGNALS, 4, 3)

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
    """lam_v, lam_w, g_hat, w_d, prev_V, prev_att, signals, margins, comp_w: views of st."""
    o1, o2, o3, o4 = n, 4 * n, 5 * n, 8 * n
    o5, o6, o7 = 9 * n, 12 * n, 12 * n + N_SIGNALS * n
    o8 = o7 + 4 * n
    return (st[0:o1], st[o1:o2].reshape((n, 3)), st[o2:o3], st[o3:o4].reshape((n, 3)),
            st[o4:o5], st[o5:o6].reshape((n, 3)), st[o6:o7].reshape((n, N_SIGNALS)),
            st[o7:o8].reshape((n, 4)), st[o8:o8 + 3 * n].reshape((n, 3)))

@kernel
def kernel_step(k, obs, held_thrust, held_surf, par, ipar, lay, tab, st, steps, nb=None):
    """:func:`control_step` for grid step k with the controller's data packed as
    :meth:`PTETCController.kernel_data` lays it out (what the closed loop's compiled
    core calls; ``nb`` the broadcast network's buffers, rx, hist, arrive (B, L) and
    idx_ext, when one is attached). Returns (Tx, delta, signals, margins)."""
    n = obs.shape[0]
    cf = _item1(par, lay, _CF)
    c = LawConstants(cf[1], cf[2], cf[3], cf[4], cf[5])
    th = Thresholds(cf[6], cf[7], cf[8], cf[9])
    opt = LawOptions(int(cf[10]), int(cf[11]), int(cf[12]), cf[13], cf[14], cf[15])
    gs, gv = _item3(par, lay, _GS), _item4(par, lay, _GV)
    s = _item1(ipar, lay, _SEG)[k]
    g = Gains(gs[s, 0], gs[s, 1], gs[s, 2], gs[s, 3], gs[s, 4], gs[s, 5], gs[s, 6], gs[s, 7],
              gv[s, 0], gv[s, 1], gv[s, 2], gv[s, 3], gv[s, 4], gv[s, 5], gs[s, 8], gs[s, 9],
              gs[s, 10])
    top = _item1(ipar, lay, _TOPO)[k]
    links = (_item1(ipar, lay, _LP), _item1(ipar, lay, _LJ), _item2(par, lay, _LW)[top])
    net_v = (_item2(par, lay, _VC), _item1(par, lay, _VW), _item2(par, lay, _VA),
             _item1(ipar, lay, _VN), _item1(par, lay, _VK))
    net_w = (_item2(par, lay, _WC), _item1(par, lay, _WW), _item2(par, lay, _WA),
             _item1(ipar, lay, _WN), _item1(par, lay, _WK))
    lam_v, lam_w, g_hat, w_d, prev_V, prev_att, signals, margins, comp_w = _state_views(st, n)
    row = tab[k]
    b = 8 + 4 * n
    thrust, delta = control_step(
        obs, held_thrust, held_surf, cf[0], params_from_array(_item1(par, lay, _PA)),
        _item2(par, lay, _J0), _item2(par, lay, _J0I), links, _item2(par, lay, _LEAD)[top], g, c, th,
        opt, net_v, net_w, row[0], row[1], row[2:5], row[5:8],
        row[8:b].reshape((n, 4)), row[b:b + 4 * n].reshape((n, 4)),
        row[b + 4 * n:b + 8 * n].reshape((n, 4)), row[b + 8 * n:b + 12 * n].reshape((n, 4)),
        ControllerState(lam_v, lam_w, g_hat, w_d, prev_V, prev_att, steps), signals, margins, comp_w,
        nb, k)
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
        Sampled on the run's time grid (step k uses row k), or error_bands on its first
        steps only: a long run then hands them over block by block (:meth:`load_block`),
        and refs may cover those first steps only too.
    band_mapping : str
        How :meth:`load_block` maps state bands to error bands (:func:`error_bands`).
    graph_switches : sequence of (t_s, Graph)
        Switching topology: from the first step at or after t_s the law uses that graph
        (its links, leader weights and error bands); ``graph`` is the first.
    dt : float
        The control step (s), the plant's step.
    surface_law, neighbour, filter_init : str
        Options (see SURFACE_LAWS, NEIGHBOUR_MODES, FILTER_INITS).
    cross_term : bool
        Keep the (P R2^-1)^T Phi_phi term of eq. (61) (the paper); drop it for tight bands.
    gain_cap : float
        rho of :func:`capped_feedback` (0: the paper; 0.5 recommended, docs/controller.md 7b).
    cross_term_limit : float
        Clip each axis of the cross term to +-this (rad/s^2); 0: unbounded, the paper
        (docs/controller.md 11).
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
                 cross_term_limit: float = 0.0,
                 g_hat0: float = 0.0,
                 lam_v0: float = 0.0, lam_w0: float = 0.0, check_loop_gain: bool = True,
                 band_mapping: str = BAND_MAPPING_NETWORK, graph_switches=()):
        for name, value, table in (("surface_law", surface_law, SURFACE_LAWS),
                                   ("neighbour", neighbour, NEIGHBOUR_MODES),
                                   ("filter_init", filter_init, FILTER_INITS)):
            if value not in table:
                raise ValueError(f"{name} must be one of {sorted(table)}, got {value!r}")
        self.aircraft = aircraft
        self.graph = Graph(np.asarray(graph.adjacency, float), np.asarray(graph.leader, float))
        self.n_uav = self.graph.adjacency.shape[0]
        # The graphs in force from steps starts[0] = 0, starts[1], ... (switching topology).
        switches = sorted(graph_switches, key=lambda sw: sw[0])
        self.graphs = [self.graph] + [Graph(np.asarray(g.adjacency, float), np.asarray(g.leader, float))
                                      for _, g in switches]
        self.graph_starts = np.array([0] + [int(np.ceil(t / dt - 1e-9)) for t, _ in switches], dtype=np.int64)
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
        self.band_mapping = band_mapping
        self.dt = float(dt)
        self.rbf_v = rbf_v
        self.rbf_w = rbf_w
        self.options = LawOptions(SURFACE_LAWS[surface_law], NEIGHBOUR_MODES[neighbour],
                                  FILTER_INITS[filter_init], 1.0 if cross_term else 0.0,
                                  float(gain_cap), float(cross_term_limit))
        if gain_cap < 0.0:
            raise ValueError(f"gain_cap must be >= 0, got {gain_cap}")
        if not cross_term_limit >= 0.0:
            raise ValueError(f"cross_term_limit must be >= 0, got {cross_term_limit}")
        self.init = (lam_v0, lam_w0, g_hat0)
        self.j0 = inertia(aircraft)
        self.j0_inv = np.linalg.inv(self.j0)
        gains = [(neighbour_loop_gain(gr.adjacency, gr.leader, seg.beta1, seg.beta2, self.thresholds.a1), q)
                 for q, gr in enumerate(self.graphs) for seg in schedule.segments]
        self.loop_gain, worst = max(gains)
        if check_loop_gain and neighbour != "none" and self.loop_gain >= 1.0:
            followers = np.flatnonzero(self.graphs[worst].leader <= 0.0)
            # A UAV without a leader link has beta2/beta_v = 1/d_i: beta2 cannot lower its row.
            fix = (f"UAV {', '.join(str(i + 1) for i in followers)} without a leader link: give them "
                   "one (topology.leader), " if followers.size else "reduce beta2, ")
            at = f" (the topology from step {self.graph_starts[worst]})" if worst else ""
            raise ValueError(
                f"neighbour loop gain {self.loop_gain:.3f} >= 1{at}: the speed law would amplify "
                f"its neighbours' thrust steps ({fix}use neighbour: none, or a trigger "
                "with a1 = 0: periodic or fixed)")
        # The same parameters packed for the compiled per-step call (kernel_step).
        n, k_grid = self.n_uav, error_bands.m1.shape[0]
        c, th, o = constants, self.thresholds, self.options
        cf = np.array([self.dt, c.mu, c.Tc, c.Tf, c.varsigma, c.iota, th.a1, th.a2, th.a3,
                       th.a4, o.surface_law, o.neighbour, o.filter_init, o.cross_term,
                       o.gain_cap, o.cross_limit], dtype=np.float64)
        links = as_python(graph_links)(np.ascontiguousarray(sum((gr.adjacency != 0.0).astype(float)
                                                                for gr in self.graphs)))
        receivers = np.repeat(np.arange(n), np.diff(links[0]))
        link_w = np.array([gr.adjacency[receivers, links[1]] for gr in self.graphs])
        #: The links i <- j of the union of the graphs (receivers, senders), in the order
        #: of graph_links (what attach_broadcast's arrivals are per).
        self.link_pairs = (receivers, links[1])
        net_v, net_w = net_arrays(rbf_v), net_arrays(rbf_w)
        gs, gv = gain_tables(schedule)
        self._par, self._ipar, self._lay = pack_items({
            _CF: cf, _PA: params_array(aircraft), _J0: self.j0, _J0I: self.j0_inv,
            _LEAD: np.array([gr.leader for gr in self.graphs]), _LW: link_w, _VC: net_v[0], _VW: net_v[1],
            _VA: net_v[2], _VK: net_v[4], _WC: net_w[0], _WW: net_w[1], _WA: net_w[2],
            _WK: net_w[4], _GS: gs, _GV: gv,
            _LP: links[0], _LJ: links[1], _VN: net_v[3], _WN: net_w[3],
            _SEG: np.zeros(k_grid, dtype=np.int64), _TOPO: np.zeros(k_grid, dtype=np.int64)})
        o_seg, o_top = self._lay[_SEG, 0], self._lay[_TOPO, 0]
        self._segs = self._ipar[o_seg:o_seg + k_grid]           # a view: gain segment per step
        self._topo = self._ipar[o_top:o_top + k_grid]           # and topology per step
        self._tab = np.empty((k_grid, 8 + 16 * n))
        self._fill(0, error_bands, ReferenceSamples(*(a[:k_grid] for a in refs)))
        self._st = np.zeros(sum(_ST_SIZES) * n)
        self._steps = np.zeros(1, dtype=np.int64)
        self._views = getattr(_state_views, "py_func", _state_views)(self._st, n)
        self.signals, self.margins = self._views[6], self._views[7]
        #: (N, 3) rad/s taken off the rate errors: a command filter's compensating signal
        #: (control/command_filter.py); zero otherwise.
        self.compensation = self._views[8]
        self.broadcast = None
        self.reset()

    def attach_broadcast(self, history: int) -> np.ndarray:
        """Receive the neighbours' packets through links (:func:`received_packets`) instead
        of directly: ``history`` steps of packets are kept (the largest link delay + 1).
        Returns the arrivals table (block_steps, L) the caller fills block by block (per
        step and link i <- j, in graph_links order: the send step of the packet arriving,
        -1 for none)."""
        n, n_links = self.n_uav, self.link_pairs[0].shape[0]
        self.broadcast = (np.zeros((n_links, 8)), np.zeros((max(1, history), n, 8)),
                          np.full((self.block_steps, n_links), -1, dtype=np.int64),
                          n + np.arange(n_links, dtype=np.int64))
        return self.broadcast[2]

    def _fill(self, k0: int, eb: ErrorBands, r: ReferenceSamples) -> None:
        """Rows of tab from step k0 on: the references r and the error bands eb (B rows each)."""
        m, n = eb.m1.shape[0], self.n_uav
        tab = self._tab[:m]
        tab[:, 0], tab[:, 1] = r.V_d, r.V_d_dot
        tab[:, 2:5], tab[:, 5:8] = r.att_d, r.att_d_dot
        for q, arr in enumerate(eb):
            tab[:, 8 + 4 * n * q:8 + 4 * n * (q + 1)] = np.asarray(arr).reshape(m, 4 * n)
        self._k0 = k0
        self._topo[:m] = self._topologies(k0, m)
        self.bands = ErrorBands(*(self._tab[:m, 8 + 4 * n * q:8 + 4 * n * (q + 1)].reshape(m, n, 4)
                                  for q in range(4)))

    def _topologies(self, k0: int, m: int) -> np.ndarray:
        """The index into ``graphs`` of steps k0..k0+m-1."""
        return np.searchsorted(self.graph_starts, k0 + np.arange(m), side="right") - 1

    @property
    def block_steps(self) -> int:
        """Steps of error bands the controller holds at a time."""
        return self._tab.shape[0]

    def load_block(self, k0: int, state_bands: StateBands, refs: ReferenceSamples | None = None) -> None:
        """Hold the references and error bands of steps k0, k0 + 1, ... (at most
        block_steps): the error bands mapped from ``state_bands`` (those steps' rows), the
        references ``refs`` (the same rows; default: rows of the refs it was built with).
        A long run's blocks, one at a time. Raises ValueError (naming the step) where a
        band is empty."""
        m = state_bands.lo.shape[0]
        if m > self.block_steps:
            raise ValueError(f"a block of {m} steps, the controller holds {self.block_steps}")
        if refs is None:
            if self.refs.V_d.shape[0] < k0 + m:
                raise ValueError(f"the references of steps {k0}..{k0 + m - 1} are needed")
            refs = ReferenceSamples(*(a[k0:k0 + m] for a in self.refs))
        # A single row is mapped twice over: the product of one row may round differently
        # from the same row in a longer block (BLAS), and the bits must not depend on
        # where a block starts.
        topo = self._topologies(k0, m)
        eb = [np.empty((m, self.n_uav, 4)) for _ in range(4)]
        for q in np.unique(topo):           # each graph maps the rows it is in force for
            rows = np.flatnonzero(topo == q)
            sb = StateBands(*(a[rows] for a in state_bands))
            rb = ReferenceSamples(*(a[rows] for a in refs))
            if rows.shape[0] == 1 and k0 + rows[0] > 0:
                sb = StateBands(*(np.concatenate([a, a]) for a in sb))
                rb = ReferenceSamples(*(np.concatenate([a, a]) for a in rb))
            part = error_bands(sb, rb, self.graphs[q], self.schedule.segments[0], self.band_mapping,
                               k0 + rows[0])
            for whole, a in zip(eb, part):
                whole[rows] = a[:rows.shape[0]]
        self._fill(k0, ErrorBands(*eb), refs)
        grid = (k0 + np.arange(m)) * self.dt
        self._segs[:m] = np.maximum(self.schedule.schedule_indices(grid), 0)

    def reset(self):
        lam_v0, lam_w0, g_hat0 = self.init
        lam_v, lam_w, g_hat, w_d, prev_V, prev_att = self._views[:6]
        lam_v[:], lam_w[:], g_hat[:] = float(lam_v0), float(lam_w0), float(g_hat0)
        if self.broadcast is not None:
            self.broadcast[0][:] = 0.0
            self.broadcast[1][:] = 0.0
        w_d[:], prev_V[:], prev_att[:] = 0.0, 0.0, 0.0
        self._views[8][:] = 0.0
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
        are views of it) and the step count, and the broadcast buffers when attached
        (:meth:`attach_broadcast`). With ``grid`` (the run's times) the gain segment of
        every step is filled in for a whole run."""
        if grid is not None:
            grid = np.asarray(grid, dtype=float)[:self._segs.shape[0]]
            self._segs[:grid.shape[0]] = np.maximum(self.schedule.schedule_indices(grid), 0)
        data = (self._par, self._ipar, self._lay, self._tab, self._st, self._steps)
        return data if self.broadcast is None else data + (self.broadcast,)

    def compute(self, k: int, t: float, obs, held_thrust, held_surf):
        """Commands (Tx (N,), delta (N, 3)) for grid step k at time t; updates
        ``signals`` and ``margins`` and advances the law's states."""
        self.gains_at(t)
        self._segs[k - self._k0] = self._seg
        thrust, delta, _, _ = kernel_step(k - self._k0, obs, held_thrust, held_surf,
                                          *self.kernel_data())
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
    ``options`` (surface_law, neighbour, filter_init, cross_term, gain_cap, cross_term_limit, g_hat0,
    lam_v0, lam_w0, check_loop_gain, graph_switches) to :class:`PTETCController`. ``state_bands`` may
    cover the first steps only: the controller then holds error bands for that many
    steps at a time (:meth:`PTETCController.load_block`)."""
    from ptetc_fdm.control.rbf import default_rate_net, default_speed_net
    graph = Graph(np.asarray(graph.adjacency, float), np.asarray(graph.leader, float))
    m = state_bands.lo.shape[0]
    eb = error_bands(state_bands, ReferenceSamples(*(a[:m] for a in refs)), graph,
                     schedule.segments[0], band_mapping)
    ctl = PTETCController(aircraft, graph, schedule, constants,
                          thresholds_from_triggers(thrust_trigger, surface_trigger), refs, eb,
                          dt, rbf_v or default_speed_net(), rbf_w or default_rate_net(),
                          band_mapping=band_mapping, **options)
    if len(ctl.graphs) > 1:                 # the bands of the steps after a switch, by their graph
        ctl.load_block(0, state_bands, ReferenceSamples(*(a[:m] for a in refs)))
    return ctl
