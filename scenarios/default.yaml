# Default scenario (used by `make run`): Manchester benchmark passenger vehicle (model A, 26 DOF)
# at 200 km/h on 2 km of tangent track with ERRI B176 low-level irregularities.
name: tangent_200kmh_erri_low
description: Model A, 200 km/h, tangent track, ERRI B176 low level irregularities
vehicle: vehicles/manchester_passenger.yaml
track: tracks/tangent_erri_low.yaml
speed: 55.556        # [m/s] = 200 km/h
distance: 2000.0     # [m]
seed: 1
post:
  settle_distance: 100.0   # [m] start-up transient left out of the metrics
