# The paper's Section 4 mission (scenarios/paper.yaml: three UAVs, 40 s, dt = 1 ms, its
# consensus graph, disturbances, triggers, law and gains) flown by Beard and McLain's
# Aerosonde (aircraft/aerosonde: a real small UAV, 11 kg, 2.9 m span, electric motor and
# 20 in propeller) with speeds and bands inside its level-flight envelope (13.8 .. 32.6 m/s
# at |alpha| <= 15 deg and full throttle: `ptetc aircraft aerosonde`). The paper's values that
# are kept are marked "paper"; every change is said where it is made (docs/aerosonde-mission.md).
# `ptetc validate` and `ptetc run` refuse a reference outside the envelope (no trim there).
name: aerosonde
description: The paper's mission on the Aerosonde, speeds 22-28 m/s and bands inside its envelope
aircraft: aerosonde
plant: jsbsim                  # `ptetc run --plant analytic` for the paper's own model
environment: matched           # `--environment standard` for standard atmosphere, WGS84, rotating Earth
dt_s: 0.001                    # paper: 40,000 periodic events in 40 s
duration_s: 40.0               # paper
log_every: 1

# Table 2 (paper): positions, altitude 100 m, attitudes; rates zero. Speeds 22, 21.5, 22 m/s
# (the paper's 20, 19.5, 20 + 2: the Aerosonde's level trim at 20 m/s needs 5.9 deg of alpha).
# Bands: speed 15 < V < 32 (inside the envelope 13.8 .. 32.6 m/s; the paper's 0 .. 100 is not);
# attitude bands the paper's: |roll_1| < 5, |roll_2,3| < 12.5; |pitch_1| < 5 + sin(0.1 t),
# |pitch_2,3| < 10 + sin(0.1 t); |yaw_1| < 5 exp(-t) + 5, |yaw_2,3| < 15 exp(-t) + 5 (degrees).
uavs:
  - x_m: -20.0
    y_m: -10.0
    altitude_m: 100.0
    V_mps: 22.0
    phi_deg: 0.0
    theta_deg: 1.0
    psi_deg: 0.0
    bands:
      speed_mps: {lower: 15.0, upper: 32.0}
      roll_deg: {abs: 5.0}
      pitch_deg: {abs: "5 + sin(0.1*t)"}
      yaw_deg: {abs: "5*exp(-t) + 5"}
  - x_m: 10.0
    y_m: 10.0
    altitude_m: 100.0
    V_mps: 21.5
    phi_deg: -0.5
    theta_deg: 0.5
    psi_deg: 0.5
    bands:
      speed_mps: {lower: 15.0, upper: 32.0}
      roll_deg: {abs: 12.5}
      pitch_deg: {abs: "10 + sin(0.1*t)"}
      yaw_deg: {abs: "15*exp(-t) + 5"}
  - x_m: 30.0
    y_m: -10.0
    altitude_m: 100.0
    V_mps: 22.0
    phi_deg: 0.0
    theta_deg: 0.0
    psi_deg: 0.0
    bands:
      speed_mps: {lower: 15.0, upper: 32.0}
      roll_deg: {abs: 12.5}
      pitch_deg: {abs: "10 + sin(0.1*t)"}
      yaw_deg: {abs: "15*exp(-t) + 5"}

# The paper's three lags (tau 1 s on 0-10 s, 0.4 s on 10-30 s, 2 s on 30-40 s) between speeds
# the Aerosonde flies: from 22 m/s toward 25 (the book's trim speed), 28, then 25 again (the
# paper's 20 -> 40 -> 55 -> 60 leaves the envelope: refused). Pitch command: the level trim's
# pitch at 25 m/s, 2.85 deg (`ptetc aircraft aerosonde`; the paper's 0 would descend at
# alpha); the law has no altitude loop, so at 22 and 28 m/s the flight path is -1.6 and +1.1 deg.
reference:
  speed_mps: {initial: 22.0, segments: [[0.0, 25.0, 1.0], [10.0, 28.0, 0.4], [30.0, 25.0, 2.0]]}
  attitude_deg: {roll: 0.0, pitch: 2.85, yaw: 0.0}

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
  cross_term: true                     # the paper's (P R2^-1)^T Phi term of eq. (61)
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
