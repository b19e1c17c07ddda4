# premo agent file: the thesis-calibrated agent (examples/agents/thesis_calibrated.yaml)
# with every air gap 0.4 times as high (faster
# cooling) and 0.3 times the adhesion: it walks fastest near 4.5 kHz and slowly at low
# frequencies. One of the two agents of `premo agent address` in docs/guide-agent-control.md.
name: fast-cooling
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
  - {name: frame_L, group: body, side: left, length: 300 um, width: 80 um, air_gap: 1.6 um}
  - {name: frame_R, group: body, side: right, length: 300 um, width: 80 um, air_gap: 1.6 um,
     gold_fraction: 0.312}      # Au-Cr on this share of the frame feeding the slower beams
  - {name: beams_L, group: beams, side: left, length: 200 um, width: 3 um, count: 8,
     air_gap: 1.1 um}
  - {name: beams_R, group: beams, side: right, length: 200 um, width: 3 um, count: 8,
     air_gap: 1.1 um, h_scale: 0.9}   # heat-transfer coefficient reduced by 10 %
  - {name: shuttle, group: foot, side: center, length: 200 um, width: 20 um, air_gap: 0.8 um}
  - {name: legs_L, group: foot, side: left, length: 200 um, width: 10 um, air_gap: 0.8 um}
  - {name: legs_R, group: foot, side: right, length: 200 um, width: 10 um, air_gap: 0.8 um}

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
  dimple: {static_friction: 0.31, dynamic_friction: 0.3, adhesion: 0.6 uN}
  foot: {static_friction: 0.31, dynamic_friction: 0.3, adhesion: 0.3 uN}   # each foot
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
