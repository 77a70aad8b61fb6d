# Which law survives real flight, on the Aerosonde? A reduced laws.yaml (docs/laws.md) on
# scenarios/aerosonde.yaml (docs/aerosonde-mission.md): the same four laws, plants and
# turbulence levels with wind.yaml's crosswind and a 1-cosine gust (moved to 5 s), but
# 10 s runs and 2 members per point instead of 40 s and 20 (48 members instead of 480), to fit
# a shared machine: the fractions below are of 2 members each, their intervals wide.
name: laws-aerosonde
description: four laws on the Aerosonde in light, moderate and severe turbulence, 2 members of 10 s each
base: ../aerosonde.yaml
seed: 2026
set:
  duration_s: 10.0
  wind:
    steady_ned_mps: [0.0, 5.0, 0.0]
    gusts:
      - {start_s: 5.0, duration_s: 2.0, amplitude_mps: 3.0, direction_ned: [0.0, 0.0, -1.0]}
    turbulence: {model: milspec, severity: light}
plants: [analytic, jsbsim]
controllers: [ptetc, baseline, "../examples/laws/lqr.py:LQRLaw", "../examples/laws/pid.py:PIDLaw"]
axes:
  - {path: wind.turbulence.severity, values: [light, moderate, severe]}
members:
  count: 2
