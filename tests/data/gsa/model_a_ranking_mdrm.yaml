# M-DRM side of the model A ranking check (tests/validation/test_mdrm_exact.py, slow): six
# suspension inputs, 3 Gauss points (13 runs) plus 20 seeded random runs that check the product
# surrogate, tangent 600 m. Its Sobol' twin is model_a_ranking_sobol.yaml (N = 128, 1024 runs,
# 79 x the 13 M-DRM runs).
kind: gsa
name: model_a_ranking_mdrm
scenarios:
  - {path: ../../../scenarios/default.yaml, name: tangent, overrides: {distance: 600.0}}
seed: 1
inputs:
  - {path: vehicle.primary.lateral.stiffness, distribution: "uniform(1.942e6, 5.826e6)"}
  - {path: vehicle.primary.longitudinal.stiffness, distribution: "uniform(15.6955e6, 47.0865e6)"}
  - {path: vehicle.primary.vertical.damping, distribution: "uniform(2.0e3, 6.0e3)"}
  - {path: vehicle.secondary.lateral.damping, distribution: "uniform(16.0e3, 48.0e3)"}
  - {path: vehicle.secondary.lateral.stiffness, distribution: "uniform(80.0e3, 240.0e3)"}
  - {path: vehicle.secondary.vertical.damping, distribution: "uniform(10.0e3, 30.0e3)"}
outputs: [wear.energy_rms, comfort.nmv, safety.track_shift_force]
method: {name: mdrm, points: 3, validation_runs: 20, validation_seed: 1}
