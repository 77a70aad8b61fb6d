# Values the book's supplement publishes for the Aerosonde, for the comparison of the aircraft
# card (`ptetc aircraft aerosonde`, docs/aircraft-card.md). Beard and McLain, Small Unmanned
# Aircraft: Theory and Practice (Princeton University Press, 2012), supplement mavsim_python:
# github.com/randybeard/mavsim_public, file mavsim_python/chap5/model_coef.py at commit
# 94ce6078a139faf458f1945e1ed7a249c3e39814 (2022-02-16; the same file up to the commit of
# 2023-01-27 that zeroed it into a template). The file is written by chap5/compute_models.py
# (the authors' solution of the chapter 5 assignment): the trim and the linear models of the
# book's section 5.4-5.5 at Va = 25 m/s, gamma = 0, straight (R = inf).
#
# Parameter set: aerosonde_parameters.py of the same supplement (coefficients.yaml of this
# folder cites commit 5a55fc6f of it). a_V3 = g = 9.81 here: the coefficients were computed
# with that file's gravity 9.81 (commit 94ce607 changed it to 9.8 after they were written).
# The file does not say its drag model; the one that reproduces its trim (alpha, elevator,
# throttle) to 1e-6 with the supplement's propeller is book eq. (4.11) with the supplement's
# C_D_p = 0 and the elevator's signed drag (tests/aircraft/test_book.py):
#     C_D = C_D_p + (C_L_0 + C_L_alpha alpha)^2 / (pi e AR) + C_D_delta_e delta_e
# i.e. no parasitic drag: 0.95 N of thrust at 25 m/s, where this project's aerosonde (linear
# C_D_0 = 0.043 on the analytic plant, a polar meeting it at 25 m/s in JSBSim) needs 9.3 N. Its
# throttle is therefore not comparable; alpha and elevator (lift and pitch moment) are.
# Every number below is copied as printed there ("%f": six decimals); units are the book's SI.
name: aerosonde
source: "randybeard/mavsim_public@94ce6078a139faf458f1945e1ed7a249c3e39814:mavsim_python/chap5/model_coef.py"
drag_model: {C_D_p: 0.0, polar: "(C_L_0 + C_L_alpha alpha)^2 / (pi e AR)", elevator: signed,
             source: "inferred: reproduces the file's trim (tests/aircraft/test_book.py)"}
trim:
  Va_mps: 25.0
  gamma_rad: 0.0
  alpha_rad: 0.050107            # alpha_trim (= theta_trim)
  theta_rad: 0.050107            # theta_trim
  u_mps: 24.968623               # x_trim[3]
  w_mps: 1.252151                # x_trim[5]
  elevator_rad: -0.125044        # u_trim[0]
  aileron_rad: 0.001837          # u_trim[1] (the propeller's torque, absent from this project's model)
  rudder_rad: -0.000303          # u_trim[2]
  throttle: 0.676775             # u_trim[3], 0..1
transfer_functions:              # book section 5.4
  a_phi1: 22.628851
  a_phi2: 130.883678
  a_theta1: 5.294738
  a_theta2: 99.947422
  a_theta3: -36.112390
  a_V1: 0.281683
  a_V2: 8.144472
  a_V3: 9.81
# Book eq. (5.43) and (5.50): x_lon = (u, w, q, theta, h), u_lon = (delta_e, delta_t);
# x_lat = (v, p, r, phi, psi), u_lat = (delta_a, delta_r). m/s, rad/s, rad, m; h up.
A_lon:
  - [-0.206724, 0.499725, -1.222177, -9.797440, -0.000000]
  - [-0.560950, -4.463854, 24.370933, -0.496241, -0.000000]
  - [0.200247, -3.992887, -5.294738, 0.000000, -0.000000]
  - [0.000000, 0.000000, 0.999974, 0.000000, -0.000000]
  - [0.050086, -0.998745, -0.000000, 24.999996, 0.000000]
B_lon:
  - [-0.138152, 8.144472]
  - [-2.586197, 0.000000]
  - [-36.112390, 0.000000]
  - [0.000000, 0.000000]
  - [-0.000000, -0.000000]
A_lat:
  - [-0.776772, 1.252151, -24.968623, 9.797686, 0.000000]
  - [-3.866744, -22.628851, 10.905041, 0.000000, 0.000000]
  - [0.783075, -0.115092, -1.227655, 0.000000, 0.000000]
  - [0.000000, 1.000000, 0.050149, 0.000000, 0.000000]
  - [0.000000, -0.000000, 1.001256, 0.000000, 0.000000]
B_lat:
  - [1.486172, 3.764969]
  - [130.883678, -1.796374]
  - [5.011735, -24.881341]
  - [0.000000, 0.000000]
  - [0.000000, 0.000000]
