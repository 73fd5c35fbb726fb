# Paper D of the thesis (Mousavi Bideleh 2014, section 5.4): global sensitivity of wear, ride comfort
# and safety to the primary and secondary suspension stiffness and damping components of a one-car
# vehicle, by M-DRM with Gauss quadrature (thesis section 4.3, Eqs. 29-31), on tangent track and in
# a curve. Model A (Manchester passenger vehicle) stands in for the paper's SIMPACK model; model C
# does not exist yet.
#
# Input ranges: each component uniform on +-50 % of its model A nominal value (scenarios/vehicles/
# manchester_passenger.yaml). The paper's own ranges were not available [U]; the 5 Gauss-Legendre
# points per input follow Zhang & Pandey's usual L = 5 [U]. Secondary longitudinal damping is 0 in
# model A and is therefore not an input.
#
#   bogie gsa scenarios/studies/paper_d_suspension.yaml -o paper_d.h5 -j 2
#   bogie gsa top paper_d.h5 --k 5            # design variables for a narrowed optimisation
kind: gsa
name: paper_d_suspension
description: Paper D - GSA of wear, comfort and safety to model A suspension components (M-DRM)
scenarios:
  - {path: ../default.yaml, name: tangent}
  - {path: ../curve_r1200.yaml, name: curve}
seed: 1   # one irregularity realisation for every run (common random numbers)
inputs:
  - {path: vehicle.primary.longitudinal.stiffness, distribution: "uniform(15.6955e6, 47.0865e6)", units: N/m}
  - {path: vehicle.primary.longitudinal.damping, distribution: "uniform(7.5e3, 22.5e3)", units: N s/m}
  - {path: vehicle.primary.lateral.stiffness, distribution: "uniform(1.942e6, 5.826e6)", units: N/m}
  - {path: vehicle.primary.lateral.damping, distribution: "uniform(1.0e3, 3.0e3)", units: N s/m}
  - {path: vehicle.primary.vertical.stiffness, distribution: "uniform(0.61e6, 1.83e6)", units: N/m}
  - {path: vehicle.primary.vertical.damping, distribution: "uniform(2.0e3, 6.0e3)", units: N s/m}
  - {path: vehicle.secondary.longitudinal.stiffness, distribution: "uniform(80.0e3, 240.0e3)", units: N/m}
  - {path: vehicle.secondary.lateral.stiffness, distribution: "uniform(80.0e3, 240.0e3)", units: N/m}
  - {path: vehicle.secondary.lateral.damping, distribution: "uniform(16.0e3, 48.0e3)", units: N s/m}
  - {path: vehicle.secondary.vertical.stiffness, distribution: "uniform(215.0e3, 645.0e3)", units: N/m}
  - {path: vehicle.secondary.vertical.damping, distribution: "uniform(10.0e3, 30.0e3)", units: N s/m}
  - {path: vehicle.secondary.yaw_stiffness, distribution: "uniform(5.25e3, 15.75e3)", units: N m/rad}
outputs:
  - wear.energy_rms
  - comfort.nmv
  - comfort.rms_lateral
  - safety.track_shift_force
  - safety.derailment_quotient
# 24 seeded random runs check the product surrogate (R^2 warning when interactions dominate).
method: {name: mdrm, points: 5, cut_point: mean, validation_runs: 24}
