# The Aerosonde UAV of Beard and McLain, Small Unmanned Aircraft: Theory and Practice
# (Princeton University Press, 2012; the first and only edition), with the parameters of the
# book's updated supplement: mavsim_python's parameters/aerosonde_parameters.py in
# github.com/randybeard/mavsim_public (commit 5a55fc6f3ed442bc10861be0001b753ebb4a78b8), cited
# below as "supplement". The supplement's propeller and motor (C_T(J), C_Q(J), KV, R_motor, i0,
# V_max; "see addendum by McLain") replace the 2012 book's S_prop, k_motor, C_prop model: JSBSim's
# brushless_dc_motor and propeller represent them (docs/aerosonde.md).
# The single source of the aircraft: the analytic plant and the controller read it, and
# `python -m ptetc_fdm.aircraft.jsbsim_xml` writes aircraft/aerosonde/aerosonde.xml from it.
# Every value is SI, with its unit and its source.
name: aerosonde
source: Beard and McLain 2012, supplement aerosonde_parameters.py
# The supplement's rate derivatives multiply p b/2V, q c/2V, r b/2V.
rate_convention: nondimensional

environment:
  rho: {value: 1.2682, unit: kg/m^3, source: supplement rho}
  g: {value: 9.81, unit: m/s^2, source: supplement gravity}

mass:
  m: {value: 11.0, unit: kg, source: supplement mass}
  Jx: {value: 0.8244, unit: kg*m^2, source: supplement Jx}
  Jy: {value: 1.135, unit: kg*m^2, source: supplement Jy}
  Jz: {value: 1.759, unit: kg*m^2, source: supplement Jz}
  # Enters J as -Jxz in elements (1,3) and (3,1), as in the book's eq. (3.13)
  Jxz: {value: 0.1204, unit: kg*m^2, source: supplement Jxz}

geometry:
  S: {value: 0.55, unit: m^2, source: supplement S_wing}
  b: {value: 2.8956, unit: m, source: supplement b}
  cbar: {value: 0.18994, unit: m, source: supplement c}

# The linear stability and control derivatives: the analytic twin (eq. (1)) and the
# controller fly these; JSBSim flies them too, with the lift and drag through stall of the
# stall section in place of CL0 + CLalpha alpha and CD0 + CD_alpha alpha.
# Surface signs are the book's (positive aileron: C_ell_delta_a > 0 here).
aero:
  CL0: {value: 0.23, unit: "1", source: supplement C_L_0}
  CLalpha: {value: 5.61, unit: 1/rad, source: supplement C_L_alpha}
  CD0: {value: 0.043, unit: "1", source: supplement C_D_0}
  CYbeta: {value: -0.98, unit: 1/rad, source: supplement C_Y_beta}
  Cl0: {value: 0.0, unit: "1", source: supplement C_ell_0}
  Clbeta: {value: -0.13, unit: 1/rad, source: supplement C_ell_beta}
  Clp: {value: -0.51, unit: "1", source: supplement C_ell_p}
  Clr: {value: 0.25, unit: "1", source: supplement C_ell_r}
  Cl_da: {value: 0.17, unit: 1/rad, source: supplement C_ell_delta_a}
  Cl_dr: {value: 0.0024, unit: 1/rad, source: supplement C_ell_delta_r}
  Cm0: {value: 0.0135, unit: "1", source: supplement C_m_0}
  Cmalpha: {value: -2.74, unit: 1/rad, source: supplement C_m_alpha}
  Cmq: {value: -38.21, unit: "1", source: supplement C_m_q}
  Cm_de: {value: -0.99, unit: 1/rad, source: supplement C_m_delta_e}
  Cn0: {value: 0.0, unit: "1", source: supplement C_n_0}
  Cnbeta: {value: 0.073, unit: 1/rad, source: supplement C_n_beta}
  Cnp: {value: 0.069, unit: "1", source: supplement C_n_p}
  Cnr: {value: -0.095, unit: "1", source: supplement C_n_r}
  Cn_da: {value: -0.011, unit: 1/rad, source: supplement C_n_delta_a}
  Cn_dr: {value: -0.069, unit: 1/rad, source: supplement C_n_delta_r}
  # beyond Table 1's set (optional keys, 0 when absent)
  CD_alpha: {value: 0.03, unit: 1/rad, source: supplement C_D_alpha}
  CD_q: {value: 0.0, unit: "1", source: supplement C_D_q}
  CD_de: {value: 0.0135, unit: 1/rad, source: supplement C_D_delta_e}
  CL_q: {value: 7.95, unit: "1", source: supplement C_L_q}
  CL_de: {value: 0.13, unit: 1/rad, source: supplement C_L_delta_e}
  CY0: {value: 0.0, unit: "1", source: supplement C_Y_0}
  CY_p: {value: 0.0, unit: "1", source: supplement C_Y_p}
  CY_r: {value: 0.0, unit: "1", source: supplement C_Y_r}
  CY_da: {value: 0.075, unit: 1/rad, source: supplement C_Y_delta_a}
  CY_dr: {value: 0.19, unit: 1/rad, source: supplement C_Y_delta_r}

# Lift and drag through stall, book eq. (4.9)-(4.11) (JSBSim only).
stall:
  M: {value: 50.0, unit: "1", source: supplement M}
  alpha0: {value: 0.47, unit: rad, source: supplement alpha0}
  e: {value: 0.9, unit: "1", source: supplement e}
  # The supplement gives C_D_p = 0.0 beside C_D_0 = 0.043; with 0 the polar of eq. (4.11)
  # would be induced drag only (0.006 at the 25 m/s trim, an eighth of the linear model's).
  # Chosen here: the C_D_p at which the polar equals the linear CD0 + CD_alpha alpha at the
  # book's trim (Va0 = 25 m/s, alpha = 0.0497 rad): CD0 + CD_alpha a - (CL0 + CLalpha a)^2 / (pi e AR)
  # = 0.03848, so that the two models meet at trim and part away from it (docs/aerosonde.md).
  CD_p: {value: 0.03848, unit: "1", source: "chosen, polar = linear drag at the 25 m/s trim"}

# Motor and propeller, the supplement's "Propeller thrust / torque parameters (see addendum
# by McLain)" (ptetc_fdm/aircraft/propulsion.py has the equations).
propulsion:
  D_prop: {value: 0.508, unit: m, source: supplement D_prop = 20 in}
  # KQ = KV = 60 / (2 pi KV) V s/rad, as in the supplement (and JSBSim's motor has one constant)
  KV: {value: 145.0, unit: rpm/V, source: supplement KV_rpm_per_volt}
  R_motor: {value: 0.042, unit: ohm, source: supplement R_motor}
  i0: {value: 1.5, unit: A, source: supplement i0}
  V_max: {value: 44.4, unit: V, source: supplement V_max = 3.7 V x 12 cells}
  C_T0: {value: 0.09357, unit: "1", source: supplement C_T0}
  C_T1: {value: -0.06044, unit: "1", source: supplement C_T1}
  C_T2: {value: -0.1079, unit: "1", source: supplement C_T2}
  C_Q0: {value: 0.005230, unit: "1", source: supplement C_Q0}
  C_Q1: {value: 0.004970, unit: "1", source: supplement C_Q1}
  C_Q2: {value: -0.01664, unit: "1", source: supplement C_Q2}
  # Not in the book (its propeller speed is the steady state): a 20 in propeller of 0.1 kg
  # as a uniform rod, m D^2 / 12; JSBSim integrates the propeller speed with it.
  Ixx: {value: 0.00215, unit: kg*m^2, source: "estimate, m D^2/12 with m = 0.1 kg"}
  blades: {value: 2, unit: "1", source: "a two-blade 20 in propeller (JSBSim's numblades)"}
  # Level flight at the book's trim speed must be within full throttle.
  check_speed: {value: 25.0, unit: m/s, source: supplement Va0 (u0 = 25)}

# Breakpoints of the JSBSim tables: alpha through stall (dense where sigma turns, 1/M wide
# about +-alpha0; 0.02 rad in the linear range keeps the drag polar's interpolation error
# below 4e-5), and the advance ratio (every 0.025: C_T within 0.05 % near trim) from the static propeller past windmilling (C_T = 0 at
# J = 0.69).
tables:
  alpha_rad:
    value: [-1.5708, -1.5, -1.4, -1.3, -1.2, -1.1, -1, -0.9, -0.8, -0.7, -0.65, -0.6, -0.56,
            -0.54, -0.53, -0.52, -0.51, -0.5, -0.49, -0.48, -0.47, -0.46, -0.45, -0.44, -0.43,
            -0.42, -0.41, -0.4, -0.38, -0.36, -0.34, -0.32, -0.3, -0.28, -0.26, -0.24, -0.22,
            -0.2, -0.18, -0.16, -0.14, -0.12, -0.1, -0.08, -0.06, -0.04, -0.02, 0, 0.02, 0.04,
            0.06, 0.08, 0.1, 0.12, 0.14, 0.16, 0.18, 0.2, 0.22, 0.24, 0.26, 0.28, 0.3, 0.32, 0.34,
            0.36, 0.38, 0.4, 0.41, 0.42, 0.43, 0.44, 0.45, 0.46, 0.47, 0.48, 0.49, 0.5, 0.51,
            0.52, 0.53, 0.54, 0.56, 0.6, 0.65, 0.7, 0.8, 0.9, 1, 1.1, 1.2, 1.3, 1.4, 1.5, 1.5708]
    unit: rad
    source: chosen here (docs/aerosonde.md)
  J:
    value: [0, 0.025, 0.05, 0.075, 0.1, 0.125, 0.15, 0.175, 0.2, 0.225, 0.25, 0.275, 0.3, 0.325, 0.35,
            0.375, 0.4, 0.425, 0.45, 0.475, 0.5, 0.525, 0.55, 0.575, 0.6, 0.625, 0.65, 0.675, 0.7,
            0.725, 0.75, 0.775, 0.8, 0.825, 0.85, 0.875, 0.9, 0.925, 0.95, 0.975, 1, 1.025, 1.05,
            1.075, 1.1, 1.125, 1.15, 1.175, 1.2]
    unit: "1"
    source: chosen here (docs/aerosonde.md)
