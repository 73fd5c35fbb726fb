# M-DRM side of the model A ranking check (tests/validation/test_mdrm_exact.py, slow): six
# suspension inputs uniform on +-20 % of the Manchester values (a component tolerance band), 3
# Gauss points (13 runs) plus 20 seeded random runs that check the product surrogate, tangent
# 2 km at 200 km/h (the default scenario: the EN 12299 95th percentile needs many 5 s blocks, a
# short run makes N_MV a rough function of the inputs). Its Sobol' twin is
# model_a_ranking_sobol.yaml (N = 256, 2048 runs, 158 x the 13 M-DRM runs).
kind: gsa
name: model_a_ranking_mdrm
scenarios:
  - {path: ../../../scenarios/default.yaml, name: tangent, overrides: {distance: 2000.0}}
seed: 1
inputs:
  - {path: vehicle.primary.lateral.stiffness, distribution: "uniform(3.1072e+06, 4.6608e+06)"}
  - {path: vehicle.primary.longitudinal.stiffness, distribution: "uniform(2.51128e+07, 3.76692e+07)"}
  - {path: vehicle.primary.vertical.damping, distribution: "uniform(3200, 4800)"}
  - {path: vehicle.secondary.lateral.damping, distribution: "uniform(25600, 38400)"}
  - {path: vehicle.secondary.lateral.stiffness, distribution: "uniform(128000, 192000)"}
  - {path: vehicle.secondary.vertical.damping, distribution: "uniform(16000, 24000)"}
outputs: [wear.energy_rms, comfort.nmv, safety.track_shift_force]
method: {name: mdrm, points: 3, validation_runs: 20, validation_seed: 1}
