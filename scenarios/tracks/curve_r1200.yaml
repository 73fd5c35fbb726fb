# Left-hand R = 1200 m curve with 150 mm cant between clothoid transitions (linear curvature and
# linear cant ramp, 1 mm/m), ERRI B176 low-level irregularities. SI units throughout.
# Balancing speed sqrt(g R D / b) = 34.3 m/s (123 km/h); at 160 km/h the cant deficiency is
# b V^2/(g R) - D = 0.102 m.
gauge: 1.435                # [m]
rail_centre_distance: 1.5   # [m]
sections:
  - {type: tangent, length: 200.0}                                            # [m]
  - {type: transition, length: 150.0}                                         # [m]
  - {type: curve, radius: 1200.0, length: 600.0, cant: 0.150, direction: left} # [m]
  - {type: transition, length: 150.0}                                         # [m]
  - {type: tangent, length: 1000.0}                                           # [m]
irregularities:
  type: psd
  spectrum: erri_b176
  level: low
  wavelength_min: 3.0       # [m]
  wavelength_max: 150.0     # [m]
  fade_in: 50.0             # [m]
