# Tangent track with irregularities read from a file. The file shipped here,
# example_measured_irregularity.csv, is SYNTHETIC (generated from the ERRI B176 low spectrum,
# see its header), standing in for a recording car file; replace it with real data.
# The path is relative to this file's folder; the irregularity columns are in mm.
gauge: 1.435                # [m]
rail_centre_distance: 1.5   # [m]
sections:
  - {type: tangent, length: 1500.0}      # [m]
irregularities:
  type: measured
  file: example_measured_irregularity.csv
  units: mm
  fade_in: 20.0             # [m]
