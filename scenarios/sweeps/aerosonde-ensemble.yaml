# The Aerosonde mission (docs/aerosonde-mission.md) as a small ensemble: its event counts are
# chaotic (docs/results.md), so the single runs of the mission table get 4 members beside them,
# each with the UAVs' initial speeds perturbed by 0.1 m/s (normal) and member 0 the scenario
# itself. `python -m ptetc_fdm.studies.aerosonde` flies it with the paper's gains and again
# with the airframe's (its --set: the gains of studies/aerosonde.py).
name: aerosonde-ensemble
description: the Aerosonde mission, both plants, relative trigger, 4 members with perturbed initial speeds
base: ../aerosonde.yaml
seed: 2027
plants: [analytic, jsbsim]
triggers: [relative]
members:
  count: 4
  nominal: true
  perturb: {"uavs.*.V_mps": {normal: 0.1}}
