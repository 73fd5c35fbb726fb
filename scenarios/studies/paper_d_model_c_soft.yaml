# Paper D of the thesis (Mousavi Bideleh 2014, section 5.4, Paper D) on model C: global sensitivity
# of wear, ride comfort, safety and running stability to 22 primary and secondary suspension
# inputs of the one-car vehicle on real S1002/UIC60 profiles, by M-DRM with L = 5 Gauss-Legendre
# points (thesis 4.3, Eqs. 29-31): 22 x 4 + 1 = 89 runs per scenario, 534 on six scenarios, plus 12
# seeded validation runs each (a PCE fit from the same runs when the product surrogate fails).
# Inputs (thesis Table 1 k^p_lmn, c^p_lmn, c^s_hmn): the primary longitudinal (yaw) and lateral
# stiffness per side of the leading and of the trailing axles (each input ties the same element
# of both bogies with also_paths), the primary vertical stiffness per side, the primary lateral and
# vertical damping of the leading and of the trailing axles, the primary longitudinal damping, the
# secondary lateral and vertical dampers per side, the yaw dampers and the secondary lateral and
# vertical stiffness. Element indices: scenarios/vehicles/manchester_passenger_c_elements.yaml.
# Scenarios: tangent at 250 km/h and curves R 3000 / 1500 / 800 / 300 / 150 m at the admissible
# speed for 150 mm cant deficiency, irregularities read from measured-format files (synthetic,
# see the files' headers). Outputs per scenario: in-loop wear (energy dissipation rms, Archard
# volume), comfort (N_MV, lateral rms), safety (track shift force, Y/Q) and running stability
# (EN 14363 sum-Y rms), and the ECF-A post-processor's wear (wear_ecfa.energy_rms: contact search,
# Hertz and FASTSIM on the real profiles, thesis Fig. 6, run inside each run by post.wear_ecfa;
# it costs 0.7-1.35x the model C run itself by scenario, CPU time: bench/paper_d.py).
# Configuration "soft": primary longitudinal stiffness 7.85 MN/m per axle box (a quarter of the
# benchmark's, a soft primary yaw stiffness for curving; model C's yaw dampers keep it stable at
# 250 km/h: check with bogie stability). Otherwise identical to paper_d_model_c_stiff.yaml.
#
#   bogie gsa scenarios/studies/paper_d_model_c_soft.yaml -o paper_d_soft.h5 -j 2
kind: gsa
name: paper_d_model_c_soft
description: Paper D - GSA of wear, comfort, safety and stability to 22 model C suspension inputs (soft primary yaw stiffness)
scenarios:
  - {path: paper_d_model_c/tangent_250.yaml, name: tangent, overrides: {post.wear_ecfa: true}}
  - {path: paper_d_model_c/curve_r3000.yaml, name: r3000, overrides: {post.wear_ecfa: true}}
  - {path: paper_d_model_c/curve_r1500.yaml, name: r1500, overrides: {post.wear_ecfa: true}}
  - {path: paper_d_model_c/curve_r800.yaml, name: r800, overrides: {post.wear_ecfa: true}}
  - {path: paper_d_model_c/curve_r300.yaml, name: r300, overrides: {post.wear_ecfa: true}}
  - {path: paper_d_model_c/curve_r150.yaml, name: r150, overrides: {post.wear_ecfa: true}}
seed: 1   # measured-format irregularities: one realisation for every run anyway
inputs:
  # &band: +-20 % component band around the configuration's nominal value
  - {path: vehicle.primary_elements.0.stiffness, also_paths: [vehicle.primary_elements.12.stiffness],
     distribution: "uniform(6.2782e+06, 9.4173e+06)", units: N/m,
     provenance: &band "unverified: +-20 % tolerance band around the configuration's nominal value; the ranges of Paper D are not in the references we hold"}   # k^p_x, leading left axles of both bogies
  - {path: vehicle.primary_elements.1.stiffness, also_paths: [vehicle.primary_elements.13.stiffness],
     distribution: "uniform(6.2782e+06, 9.4173e+06)", units: N/m, provenance: *band}   # k^p_x, leading right axles of both bogies
  - {path: vehicle.primary_elements.6.stiffness, also_paths: [vehicle.primary_elements.18.stiffness],
     distribution: "uniform(6.2782e+06, 9.4173e+06)", units: N/m, provenance: *band}   # k^p_x, trailing left axles of both bogies
  - {path: vehicle.primary_elements.7.stiffness, also_paths: [vehicle.primary_elements.19.stiffness],
     distribution: "uniform(6.2782e+06, 9.4173e+06)", units: N/m, provenance: *band}   # k^p_x, trailing right axles of both bogies
  - {path: vehicle.primary_elements.2.stiffness, also_paths: [vehicle.primary_elements.14.stiffness],
     distribution: "uniform(3.1072e+06, 4.6608e+06)", units: N/m, provenance: *band}   # k^p_y, leading left axles
  - {path: vehicle.primary_elements.3.stiffness, also_paths: [vehicle.primary_elements.15.stiffness],
     distribution: "uniform(3.1072e+06, 4.6608e+06)", units: N/m, provenance: *band}   # k^p_y, leading right axles
  - {path: vehicle.primary_elements.8.stiffness, also_paths: [vehicle.primary_elements.20.stiffness],
     distribution: "uniform(3.1072e+06, 4.6608e+06)", units: N/m, provenance: *band}   # k^p_y, trailing left axles
  - {path: vehicle.primary_elements.9.stiffness, also_paths: [vehicle.primary_elements.21.stiffness],
     distribution: "uniform(3.1072e+06, 4.6608e+06)", units: N/m, provenance: *band}   # k^p_y, trailing right axles
  - {path: vehicle.primary_elements.4.stiffness, also_paths: [vehicle.primary_elements.10.stiffness, vehicle.primary_elements.16.stiffness, vehicle.primary_elements.22.stiffness],
     distribution: "uniform(976000, 1.464e+06)", units: N/m, provenance: *band}   # k^p_z, left side, every axle
  - {path: vehicle.primary_elements.5.stiffness, also_paths: [vehicle.primary_elements.11.stiffness, vehicle.primary_elements.17.stiffness, vehicle.primary_elements.23.stiffness],
     distribution: "uniform(976000, 1.464e+06)", units: N/m, provenance: *band}   # k^p_z, right side, every axle
  - {path: vehicle.primary_elements.2.damping, also_paths: [vehicle.primary_elements.3.damping, vehicle.primary_elements.14.damping, vehicle.primary_elements.15.damping],
     distribution: "uniform(1600, 2400)", units: N s/m, provenance: *band}   # c^p_y, leading axles, both sides
  - {path: vehicle.primary_elements.8.damping, also_paths: [vehicle.primary_elements.9.damping, vehicle.primary_elements.20.damping, vehicle.primary_elements.21.damping],
     distribution: "uniform(1600, 2400)", units: N s/m, provenance: *band}   # c^p_y, trailing axles, both sides
  - {path: vehicle.primary_elements.4.damping, also_paths: [vehicle.primary_elements.5.damping, vehicle.primary_elements.16.damping, vehicle.primary_elements.17.damping],
     distribution: "uniform(3200, 4800)", units: N s/m, provenance: *band}   # c^p_z, leading axles, both sides
  - {path: vehicle.primary_elements.10.damping, also_paths: [vehicle.primary_elements.11.damping, vehicle.primary_elements.22.damping, vehicle.primary_elements.23.damping],
     distribution: "uniform(3200, 4800)", units: N s/m, provenance: *band}   # c^p_z, trailing axles, both sides
  - {path: vehicle.primary.longitudinal.damping,
     distribution: "uniform(12000, 18000)", units: N s/m, provenance: *band}   # c^p_x, every axle box
  - {path: vehicle.secondary_elements.0.damping, also_paths: [vehicle.secondary_elements.4.damping],
     distribution: "uniform(25600, 38400)", units: N s/m, provenance: *band}   # c^s_y, left side, both bogies
  - {path: vehicle.secondary_elements.1.damping, also_paths: [vehicle.secondary_elements.5.damping],
     distribution: "uniform(25600, 38400)", units: N s/m, provenance: *band}   # c^s_y, right side, both bogies
  - {path: vehicle.secondary_elements.2.damping, also_paths: [vehicle.secondary_elements.6.damping],
     distribution: "uniform(16000, 24000)", units: N s/m, provenance: *band}   # c^s_z, left side, both bogies
  - {path: vehicle.secondary_elements.3.damping, also_paths: [vehicle.secondary_elements.7.damping],
     distribution: "uniform(16000, 24000)", units: N s/m, provenance: *band}   # c^s_z, right side, both bogies
  - {path: vehicle.yaw_damper.damping,
     distribution: "uniform(120000, 180000)", units: N s/m, provenance: *band}   # yaw dampers
  - {path: vehicle.secondary.lateral.stiffness,
     distribution: "uniform(128000, 192000)", units: N/m, provenance: *band}   # k^s_y, every secondary spring
  - {path: vehicle.secondary.vertical.stiffness,
     distribution: "uniform(344000, 516000)", units: N/m, provenance: *band}   # k^s_z, every secondary spring
outputs:
  - wear.energy_rms
  - wear.archard_volume
  - wear_ecfa.energy_rms
  - comfort.nmv
  - comfort.rms_lateral
  - safety.track_shift_force
  - safety.derailment_quotient
  - safety.stability_rms
method: {name: mdrm, points: 5, cut_point: mean, validation_runs: 12, escalate: [pce]}
