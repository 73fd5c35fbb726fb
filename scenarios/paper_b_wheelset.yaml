# Paper B: single wheelset on real S1002/UIC60 profiles (contact table) with the Manchester
# primary suspension to a track-following frame, 160 km/h on tangent track with ERRI B176
# low-level irregularities.
name: paper_b_wheelset_160kmh
description: Single wheelset, S1002/UIC60 contact table, 160 km/h, tangent, ERRI B176 low
vehicle: vehicles/single_wheelset_s1002.yaml
track: tracks/tangent_erri_low.yaml
speed: 44.444        # [m/s]
distance: 1000.0     # [m]
seed: 3
post:
  settle_distance: 50.0   # [m]
