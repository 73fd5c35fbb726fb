# CI-sized variant of paper_d_suspension.yaml: four inputs, 3 Gauss points (9 runs per scenario),
# tangent 600 m (enough for the EN 12299 comfort blocks) and curve 500 m.
#   bogie gsa scenarios/studies/paper_d_suspension_ci.yaml -o paper_d_ci.h5
kind: gsa
name: paper_d_suspension_ci
description: Paper D (CI size) - primary and secondary lateral components, M-DRM with 3 points
scenarios:
  - {path: ../default.yaml, name: tangent, overrides: {distance: 600.0}}
  - {path: ../curve_r1200.yaml, name: curve, overrides: {distance: 500.0}}
seed: 1
inputs:
  - {path: vehicle.primary.lateral.stiffness, distribution: "uniform(1.942e6, 5.826e6)", units: N/m}
  - {path: vehicle.primary.longitudinal.stiffness, distribution: "uniform(15.6955e6, 47.0865e6)", units: N/m}
  - {path: vehicle.secondary.lateral.damping, distribution: "uniform(16.0e3, 48.0e3)", units: N s/m}
  - {path: vehicle.secondary.lateral.stiffness, distribution: "uniform(80.0e3, 240.0e3)", units: N/m}
outputs: [wear.energy_rms, comfort.nmv, safety.track_shift_force]
method: {name: mdrm, points: 3}
