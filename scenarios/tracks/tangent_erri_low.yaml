# Straight track with ERRI B176 low-level irregularities ("German high-speed low interference"),
# wavelengths 3-150 m, all four channels. SI units throughout. The alignment continues as
# tangent past its last section, so any run length works.
gauge: 1.435                # [m]
rail_centre_distance: 1.5   # [m]
sections:
  - {type: tangent, length: 10000.0}     # [m]
irregularities:
  type: psd
  spectrum: erri_b176
  level: low
  wavelength_min: 3.0       # [m]
  wavelength_max: 150.0     # [m]
  fade_in: 50.0             # [m] raised-cosine ramp from s = 0
