# yaml-language-server: $schema=../docs/scenario.schema.json
# The smallest closed-loop scenario: every field not written here has its default
# (docs/scenario-reference.md): the prescribed-time law with the project's recommended
# options and the paper's constants and gains, the relative trigger, the analytic plant,
# the line 1-2-3 with every UAV seeing the leader, no disturbances.
name: minimal
dt_s: 0.001
duration_s: 10.0
uavs:
  - {x_m: -20.0, y_m: -10.0, V_mps: 20.0, theta_deg: 1.0}
  - {x_m: 10.0, y_m: 10.0, V_mps: 19.5, phi_deg: -0.5, theta_deg: 0.5, psi_deg: 0.5}
  - {x_m: 30.0, y_m: -10.0, V_mps: 20.0}
reference:
  speed_mps: {initial: 20.0, segments: [[0.0, 40.0, 1.0]]}
controller: {}
