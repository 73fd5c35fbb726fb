# Single wheelset of Paper B on real profiles: S1002 wheels on UIC60 rails canted 1:40
# (Manchester contact benchmark files in profiles/), contact by a pre-computed contact table
# (rolling radii, contact angles, contact positions as functions of the lateral shift), attached
# through the Manchester primary suspension to a frame that follows the track irregularities.
vehicle:
  model: wheelset
  name: single_wheelset_s1002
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
    rolling_radius: 0.46          # [m] nominal (tape circle)
    half_contact_distance: 0.75   # [m]
    creep_law: shen_hedrick_elkins
    normal_contact: table
    friction_coefficient: 0.3
    profiles:
      wheel: s1002_wheel_mbench_v3.prw
      rail: uic60_rail_mbench_v3_canted_1in40.prr
      inclination: none           # the rail file is already canted 1:40
      back_to_back: 1.360         # [m]
