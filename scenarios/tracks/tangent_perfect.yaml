# Straight track without irregularities (for benchmarks with analytic answers).
gauge: 1.435                # [m]
rail_centre_distance: 1.5   # [m]
sections:
  - {type: tangent, length: 10000.0}     # [m]
irregularities: {type: none}
