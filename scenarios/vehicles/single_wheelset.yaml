# Single wheelset of Paper B: 5 DOF (lateral, vertical, roll, yaw, spin), elastic Hertzian
# normal contact, attached through the Manchester primary suspension (per axle box) to a frame
# that follows the track irregularities.
vehicle:
  model: wheelset
  name: single_wheelset
  wheelset: {mass: 1813.0, roll_inertia: 1120.0, pitch_inertia: 112.0, yaw_inertia: 1120.0}
  support: primary
  frame: track_following
  primary:
    longitudinal: {stiffness: 31391.0e3, damping: 15.0e3}
    lateral: {stiffness: 3884.0e3, damping: 2.0e3}
    vertical: {stiffness: 1220.0e3, damping: 4.0e3}
  primary_half_spacing: 1.0
  static_axle_load: 109.1e3
  contact:
    conicity: 0.2
    rolling_radius: 0.46
    half_contact_distance: 0.75
    creep_law: shen_hedrick_elkins
    normal_contact: elastic
    friction_coefficient: 0.3
