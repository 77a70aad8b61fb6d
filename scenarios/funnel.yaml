# Far from consensus, with funnels that close in 0.6 s: the paper's claim of
# consensus within 0.6 s written as a state constraint. It shows what the
# state transformation buys: the prescribed-time law keeps every state inside,
# the linear baseline (controller.baseline) does not know the bands.
# Everything not stated here is paper.yaml's (docs/controller.md, docs/analysis.md).
name: funnel
description: far start (docs/controller.md section 8) with bands shrinking as exp(-5 t) to +-1 (m/s, deg)
aircraft: ptetc_uav
plant: analytic
environment: matched
dt_s: 0.001
duration_s: 5.0
log_every: 1
stop_on_band_exit: false       # count violations, do not stop

# Start: V0 = 14, 20, 26 m/s against V_d(0) = 20; attitudes 3-6 deg off (docs/controller.md 8).
# Bands around the reference, every UAV: speed V_d(t) +- (8 exp(-5 t) + 1) m/s (V_d = 40 - 20 exp(-t)
# on 0-10 s, the paper's first segment), roll, pitch, yaw +- (7 exp(-5 t) + 1) deg:
# half-widths 3.9 m/s, 3.6 deg at 0.2 s; 2.1 m/s, 1.9 deg at 0.4 s; 1.4 m/s, 1.35 deg at 0.6 s.
# (These bands follow the first reference segment: keep duration_s <= 10.)
# Results and the baseline's behaviour: docs/analysis.md section 5.
uavs:
  - {x_m: -20.0, y_m: -10.0, altitude_m: 100.0, V_mps: 14.0, phi_deg: 4.0, theta_deg: 3.0, psi_deg: 5.0, bands: &funnel
      {speed_mps: {lower: "40 - 20*exp(-t) - 8*exp(-5*t) - 1", upper: "40 - 20*exp(-t) + 8*exp(-5*t) + 1"},
       roll_deg: {abs: "7*exp(-5*t) + 1"}, pitch_deg: {abs: "7*exp(-5*t) + 1"}, yaw_deg: {abs: "7*exp(-5*t) + 1"}}}
  - {x_m: 10.0, y_m: 10.0, altitude_m: 100.0, V_mps: 20.0, phi_deg: -5.0, theta_deg: -4.0, psi_deg: -4.0, bands: *funnel}
  - {x_m: 30.0, y_m: -10.0, altitude_m: 100.0, V_mps: 26.0, phi_deg: 3.0, theta_deg: 5.0, psi_deg: 6.0, bands: *funnel}

# Paper: a first-order lag from 20 m/s toward 40 (tau 1 s) on 0-10 s, 55 (0.4 s)
# on 10-30 s, 60 (2 s) on 30-40 s; attitude command zero.
reference:
  speed_mps: {initial: 20.0, segments: [[0.0, 40.0, 1.0], [10.0, 55.0, 0.4], [30.0, 60.0, 2.0]]}
  attitude_deg: {roll: 0.0, pitch: 0.0, yaw: 0.0}

# Figure 1 is not in the text. Our choice (section 6): the undirected line
# 1-2-3, every UAV receiving the reference (eq. 23 has beta1 (V_i - V_d) for all).
topology:
  edges: [[1, 2], [2, 3]]
  leader: [1, 2, 3]

# Paper: d_v for all UAVs; d_w for UAVs 2 and 3 (the text names none for UAV 1).
disturbances:
  d_v_mps2: ["0.25*sin(t)", "0.4*cos(2*t)", "0.3*cos(t)"]
  d_w_radps2:
    2: ["0.3*cos(2*t)", "0.5*sin(2*t)", "0.25*sin(t)"]
    3: ["0.3*cos(2*t)", "0.5*sin(2*t)", "0.25*sin(t)"]

# Paper: a1 = 0.6, a2 = 1 (N); a3 = 0.5, a4 = 1 (read as 1 degree).
# `fixed` uses a2 and a4 alone (the paper's static rule), `periodic` sends every step.
triggers:
  kind: relative
  thrust_N: {a_rel: 0.6, a_abs: 1.0}
  surfaces_deg: {a_rel: 0.5, a_abs: 1.0}

controller:
  law: ptetc
  surface_law: certainty_equivalence   # (60) as read diverges in every case tried (section 3)
  neighbour: model                     # neighbours send V, model V_dot, attitude, R2^-1 w (section 4)
  band_mapping: network                # keeps the states in band whatever the neighbours do (section 5)
  filter_init: rate
  cross_term: false                    # bands below ~5 deg: the term stiffens the loop (controller.md 7c)
  gain_cap: 0.5                        # sampled-data cap, |feedback| <= (0.5/dt)|x| (section 7b)
  check_loop_gain: true
  initial_lambda_v: 0.0
  initial_lambda_w: 0.0
  initial_g_hat: 0.0
  constants:
    mu: 0.13                           # paper
    Tc_s: 3.0                          # paper
    Tf_s: 0.3                          # paper: 1 s; with 1 s the relative surface trigger oscillates (section 7a)
    varsigma: 0.1                      # paper
    iota: 0.1                          # not given; used by surface_law: paper only
  gains:
    beta1: 1.0                         # not given (section 6)
    beta2: 0.05                        # not given: neighbour loop gain 0.105 < 1, non-empty bands
    beta3: 1.0                         # not given
    beta4: 0.05                        # not given
    k11: 20.0                          # paper (UAV 2 switches to 15 after 10 s, below)
    k12: 20.0                          # paper
    gamma_v: 10.0                      # paper
    chi_v: 0.15                        # paper
    k21: [[5.0], [10.0], [5.0]]        # paper: 5 I, 10 I, 5 I
    k22: [[5.0], [15.0], [5.0]]        # paper: 5 I, 15 I, 5 I
    k31: [[20.0, 25.0, 25.0], [5.0, 5.0, 5.0], [55.0, 55.0, 55.0]]   # paper
    k32: [[20.0, 25.0, 25.0], [5.0, 5.0, 5.0], [55.0, 55.0, 55.0]]   # paper
    gamma_w: 0.25                      # paper
    chi_w1: [[1.0, 0.01, 0.01], [0.01, 0.01, 0.01], [1.0, 1.0, 0.01]] # paper
    eta_w: 0.001                       # paper
    chi_w2: 0.5                        # paper
    chi_w3: 0.5                        # paper
  switches:                            # paper: UAV 2's k11, k12 = 15 after t = 10 s
    - {t_s: 10.0, uav: 2, gain: k11, value: 15.0}
    - {t_s: 10.0, uav: 2, gain: k12, value: 15.0}
  # Not given: RBF inputs, centres and widths (section 2). Speed net over
  # (V [m/s], alpha [rad], beta [rad]); rate net over (p, q, r) [rad/s], shared by the axes.
  rbf_speed:
    centres: [[20.0, 40.0, 60.0, 80.0], [-0.2, 0.0, 0.2], [-0.1, 0.0, 0.1]]
    widths: [20.0, 0.2, 0.1]
  rbf_rate:
    centres: [[-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0], [-1.0, 0.0, 1.0]]
    widths: [1.0, 1.0, 1.0]

# Tracking errors x_i - x_d must settle into these bands (the summary's settling times).
analysis:
  settle_speed_mps: 0.5
  settle_angle_deg: 0.5
