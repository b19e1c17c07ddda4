# premo tolerance file: what a MEMS process holds (issue 19), for `premo agent robustness`.
#
# Uniform within +- the tolerance of each value in the agent file. Air gaps +- 0.25 um, each
# section on its own (the worst case: sections on different layers or sites of the die); beam
# widths +- 0.2 um per beam set (lithography and etch); friction coefficients +- 10 %, one
# factor on mu_s and mu_d of every contact (one material pair, poly-Si on the substrate).
# Adhesion is not listed: it sets which contact slips (thesis eq. 7.16), see
# docs/guide-agent-readings.md.
distribution: uniform
parameters:
  - {parameter: air_gap, sections: all, tolerance: 0.25 um}
  - {parameter: width, sections: [beams_L, beams_R], tolerance: 0.2 um}
  - {parameter: friction, contacts: all, relative: 0.1, together: true}
readings:                      # every combination is evaluated on the same draws
  conduction: [half-sections, eq7.8]
  heat_transfer: [multiplier, gap]
