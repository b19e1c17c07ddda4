# premo tolerance file: what a MEMS process holds (issue 19), for `premo agent robustness`.
#
# Each entry draws the parameter of every listed section (or contact) independently, uniformly
# within +- the tolerance of its value in the agent file. Air gaps +- 0.25 um (sacrificial
# layer thickness), beam widths +- 0.2 um (lithography and etch), friction coefficients +- 10 %
# (mu_s and mu_d of a contact scaled together); the rest are assumptions of this file.
distribution: uniform
parameters:
  - {parameter: air_gap, sections: all, tolerance: 0.25 um}
  - {parameter: width, sections: [beams_L, beams_R], tolerance: 0.2 um}
  - {parameter: friction, contacts: all, relative: 0.1}
  - {parameter: adhesion, contacts: all, relative: 0.1}
  - {parameter: gold_fraction, sections: [frame_R], tolerance: 0.01}
  - {parameter: absorptance, relative: 0.02}
  - {parameter: irradiance, relative: 0.02}
readings:                      # every combination is evaluated on the same draws
  conduction: [half-sections, eq7.8]
  heat_transfer: [multiplier, gap]
