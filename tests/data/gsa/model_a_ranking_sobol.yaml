# Sobol' reference for the model A ranking check: N = 256, 2048 runs (158 x the M-DRM study);
# regenerate model_a_ranking_sobol_reference.json with tests/data/gsa/make_reference.py.
kind: gsa
name: model_a_ranking_sobol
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
method: {name: sobol, samples: 256, seed: 7}
