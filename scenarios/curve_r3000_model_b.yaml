# Model B in the R = 3000 m curve (100 mm cant, ERRI B176 low) at the maximum admissible
# speed for 150 mm cant deficiency, computed on loading: sqrt(g R (h + h_d) / s) = 70.04 m/s
# (252.1 km/h); quasi-static lateral acceleration g h_d / s = 0.981 m/s^2 in the track
# plane. Runs through the whole curve and 50 m beyond the exit transition.
# 252 km/h is above the speed from which the benchmark vehicle (no yaw dampers) hunts on these
# profiles (about 55 m/s): the leading wheelset runs flange to flange (about +-10 mm). With the
# automatic 1 ms step the run lifted a wheel at 393 m (numerical: the run is repeated at 0.5 ms,
# see the result's time_step_note). curve_r3000_model_c.yaml runs the same curve with the model
# C vehicle, whose yaw dampers keep it stable.
name: curve_r3000_model_b
description: Model B, R = 3000 m curve, 100 mm cant, admissible speed for 150 mm cant deficiency, ERRI B176 low
vehicle: vehicles/manchester_passenger_b.yaml
track: tracks/curve_r3000_erri_low.yaml
speed: {cant_deficiency: 0.150}   # [m] -> 70.04 m/s
distance: 800.0     # [m]
seed: 1
post:
  settle_distance: 50.0   # [m]
