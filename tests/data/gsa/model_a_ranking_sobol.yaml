# Sobol' reference for the model A ranking check: N = 128, 1024 runs (79 x the M-DRM study).
kind: gsa
name: model_a_ranking_sobol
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
method: {name: sobol, samples: 128, seed: 7}
