# Manchester benchmark vehicle 1 (passenger), model A (26 DOF, thesis Fig. 1).
# Parameters: REFERENCES.md section 1.1 (source A); SI units. Primary values per axle box,
# secondary values per side. See bogie_cli/config/vehicle.py for the documented choices
# (1220 kN/m primary vertical stiffness, Kalker coefficients derived for S1002/UIC60).
vehicle:
  model: model_a
  name: manchester_passenger
  carbody: {mass: 32000.0, roll_inertia: 56800.0, pitch_inertia: 1.97e6, yaw_inertia: 1.97e6,
            cg_height: 1.8}
  bogie_frame: {mass: 2615.0, roll_inertia: 1722.0, pitch_inertia: 1476.0, yaw_inertia: 3067.0,
                cg_height: 0.6}
  wheelset: {mass: 1813.0, roll_inertia: 1120.0, pitch_inertia: 112.0, yaw_inertia: 1120.0}
  geometry:
    half_wheelbase: 1.28
    half_bogie_distance: 9.5
    primary_half_spacing: 1.0
    secondary_half_spacing: 1.0
    secondary_height: 0.8275
    primary_height: 0.46
    floor_height: 1.2          # assumed, not part of the benchmark
  primary:
    longitudinal: {stiffness: 31391.0e3, damping: 15.0e3}
    lateral: {stiffness: 3884.0e3, damping: 2.0e3}
    vertical: {stiffness: 1220.0e3, damping: 4.0e3}
  secondary:
    longitudinal: {stiffness: 160.0e3, damping: 0.0}
    lateral: {stiffness: 160.0e3, damping: 32.0e3}
    vertical: {stiffness: 430.0e3, damping: 20.0e3}
    yaw_stiffness: 10.5e3
    anti_roll_stiffness: 940.0e3
  contact:
    conicity: 0.2
    rolling_radius: 0.46
    half_contact_distance: 0.75
    creep_law: shen_hedrick_elkins
    friction_coefficient: 0.3
    creep_coefficient_longitudinal: 16.7e6
    creep_coefficient_lateral: 12.6e6
    creep_coefficient_spin_lateral: 23.0e3
    creep_coefficient_spin: 277.0
    # Contact angle: null (default) is a true cone, atan(conicity) = 0.197 rad, whose spin
    # creepage sin(angle)/r0 = 0.43 1/m gives each wheel an f23 spin force of about 10 kN and
    # dominates wear.energy_rms. S1002 on UIC60 1:40 touches at 0.024 rad when centred (the
    # contact table of scenarios/vehicles/single_wheelset_s1002.yaml); set it for an
    # equivalent cone closer to the real profiles:
    # contact_angle: 0.024   # [rad]
    gravitational_stiffness: true
    spin_creep: true
    flange: {clearance: 0.0075, stiffness: 2.0e7}
