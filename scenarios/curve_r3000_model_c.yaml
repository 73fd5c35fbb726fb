# Model C (yaw dampers, traction rods) in the R = 3000 m curve (100 mm cant, ERRI B176 low) at
# the maximum admissible speed for 150 mm cant deficiency, computed on loading: sqrt(g R (h + h_d) / s) = 70.04 m/s
# (252.1 km/h); quasi-static lateral acceleration g h_d / s = 0.981 m/s^2 in the track
# plane. Runs through the whole curve and 50 m beyond the exit transition.
# The model B vehicle hunts at this speed (curve_r3000_model_b.yaml: flange to flange).
name: curve_r3000_model_c
description: Model C, R = 3000 m curve, 100 mm cant, admissible speed for 150 mm cant deficiency, ERRI B176 low
vehicle: vehicles/manchester_passenger_c.yaml
track: tracks/curve_r3000_erri_low.yaml
speed: {cant_deficiency: 0.150}   # [m] -> 70.04 m/s
distance: 800.0     # [m]
seed: 1
post:
  settle_distance: 50.0   # [m]
