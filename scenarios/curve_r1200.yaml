# Model A through an R = 1200 m curve with cant, transitions and low-level irregularities.
name: curve_r1200_160kmh
description: Model A, 160 km/h, R 1200 m curve with 150 mm cant, ERRI B176 low level irregularities
vehicle: vehicles/manchester_passenger.yaml
track: tracks/curve_r1200.yaml
speed: 44.444        # [m/s] = 160 km/h
distance: 1500.0     # [m]
seed: 2
post:
  settle_distance: 100.0   # [m]
