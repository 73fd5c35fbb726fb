# Reverse ("S") curve: left R = 800 m, reverse clothoid through zero curvature, right R = 800 m,
# 100 mm cant each, ideal track (no irregularities) for quasi-static curving checks. SI units.
gauge: 1.435                # [m]
rail_centre_distance: 1.5   # [m]
sections:
  - {type: tangent, length: 200.0}
  - {type: transition, length: 100.0}
  - {type: curve, radius: 800.0, length: 300.0, cant: 0.100, direction: left}
  - {type: transition, length: 200.0}
  - {type: curve, radius: 800.0, length: 300.0, cant: 0.100, direction: right}
  - {type: transition, length: 100.0}
  - {type: tangent, length: 500.0}
irregularities: {type: none}
