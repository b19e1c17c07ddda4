# premo agent file: the bundled default 3-DOF laser-driven micro-agent (thesis section 7.5),
# a steering design that keeps its crossover under the readings of the thesis model and under
# MEMS tolerances (issue 19; docs/guide-agent-readings.md).
#
# Every dimensional value states its unit (pint syntax). Materials: thesis table 7.5.
# Geometry: chosen for premo (the thesis gives no drawing with dimensions). At the thesis drive
# (2 ms period, 50 % duty, 0.4 W/mm^2) the forward velocity peaks at 1124 Hz and the angular
# velocity changes sign at 1249 Hz (1202 Hz with the eq. 7.8 conduction reading).
#
# How it steers. The two actuators differ in stiffness, not only in time constant: the left
# one has 4 wide beams (6 um), the right one 16 narrow beams (3 um) on the lower, 2 um air
# gap (Poly-1 in PolyMUMPs; the left beams sit on 2.75 um, Poly-2). The stiffer right actuator
# loses less of its deflection to friction (F/k), so it keeps walking at higher frequencies;
# the lower gap and the gold on the frame that feeds it lower its swing at low frequencies.
# The two sides' velocity curves cross at a clear angle, so the crossover survives the
# tolerances of examples/agents/tolerances/mems.yaml (air gaps +-0.25 um, widths +-0.2 um,
# friction +-10 %): it exists in 100 % of 1000 samples (99.3 % with the eq. 7.8 reading). No
# h_scale is used, so the two heat-transfer readings give the same agent. The adhesion
# (2.7 uN at the dimple, 1.35 uN per foot) keeps the dimple and foot loads balanced (thesis
# eq. 7.16) and sets the peak. The thesis-calibrated agent that was the default before is
# examples/agents/thesis_calibrated.yaml. `premo agent ... --symmetric` mirrors the left side
# (equal beams and gaps, no gold, unit h_scale).
name: robust-3dof
thickness: 1.5 um            # polysilicon structural layer H (table 7.5)
ambient: 300 K               # substrate temperature T_inf
max_temperature: 900 K       # warn above this (material limit of section 7.5.5)

material:                    # table 7.5
  density: 2330 kg/m^3
  specific_heat: 700 J/(kg*K)
  conductivity: 130 W/(m*K)
  youngs_modulus: 169 GPa
  thermal_expansion: 2.6e-6 1/K
  reflectivity: 0.3          # silicon at 800 nm
  absorption: 1e5 1/m        # silicon at 800 nm
  gold_reflectivity: 0.97    # Au-Cr film near 800 nm
  air_conductivity: 0.026 W/(m*K)

# Lumped control volumes (fig. 7.28). group: mass split of fig. 7.29 (body -> m1 at the
# dimple, foot -> m2 at the feet, beams half to each); side: which walker it belongs to.
sections:
  - {name: frame_L, group: body, side: left, length: 300 um, width: 80 um, air_gap: 4 um}
  - {name: frame_R, group: body, side: right, length: 300 um, width: 80 um, air_gap: 4 um,
     gold_fraction: 0.27}       # Au-Cr on this share of the frame feeding the stiff beams
  - {name: beams_L, group: beams, side: left, length: 200 um, width: 6 um, count: 4,
     air_gap: 2.75 um}          # 4 wide beams: the compliant actuator
  - {name: beams_R, group: beams, side: right, length: 200 um, width: 3 um, count: 16,
     air_gap: 2 um}             # 16 narrow beams on the lower gap: the stiff actuator
  - {name: shuttle, group: foot, side: center, length: 200 um, width: 20 um, air_gap: 2 um}
  - {name: legs_L, group: foot, side: left, length: 200 um, width: 10 um, air_gap: 2 um}
  - {name: legs_R, group: foot, side: right, length: 200 um, width: 10 um, air_gap: 2 um}

links:                       # conduction paths between neighbouring sections (eq. 7.8)
  - [frame_L, frame_R]
  - [frame_L, beams_L]
  - [frame_R, beams_R]
  - [beams_L, shuttle]
  - [beams_R, shuttle]
  - [shuttle, legs_L]
  - [shuttle, legs_R]

air_links: []                # conduction across in-plane air gaps, e.g.
#  - {between: [beams_L, frame_L], gap: 2 um, facing_length: 200 um}

actuators:                   # chevron beam sets driving the left and right legs
  left: beams_L
  right: beams_R
  initial_angle: 0.0175 rad  # theta0 (table 7.5)

contacts:
  dimple: {static_friction: 0.31, dynamic_friction: 0.3, adhesion: 2.7 uN}
  foot: {static_friction: 0.31, dynamic_friction: 0.3, adhesion: 1.35 uN}  # each foot
  tilt_rest: 0.0375 rad      # surface inclination (table 7.5)
  tilt_contracted: 0.0375 rad

body:
  track: 300 um              # distance between the two feet
  leg_length: 200 um         # L_L of eq. 7.21
  shuttle_width: 20 um       # W_s1 of eq. 7.21

laser:
  irradiance: 0.4 W/mm^2
  period: 2 ms
  duty: 0.5
