# premo netlist: pseudo bimorph leg, thesis table 7.3
# written by: premo actuator new bimorph
# lengths in um; bare temperature rises in K; see premo.actuator.generators
name: pseudo bimorph leg, thesis table 7.3
units: {length: um}
material: {E: 169 GPa, nu: 0.22, density: 2330 kg/m^3, alpha: 2.6e-6 /K, k: 130 W/m/K}
thickness: 2 um
elements: 8
parameters: {w_anchor: 20, l_leg: 260, l_short: 100, l_thick: 140, w_thick: 11, w_thin: 4, w_gap: 2,
  w_short: 4}
nodes:
  hot_anchor: [0, 0]
  tip: [l_leg, 0]
  bend: [l_leg, w_thick/2 + w_gap + w_thin/2]
  elbow: [l_leg - l_short - l_thick + l_short, w_thick/2 + w_gap + w_thin/2]
  knee: [l_leg - l_short - l_thick + l_short, w_gap + w_thin/2 + w_short/2]
  cold_anchor: [l_leg - l_short - l_thick, w_gap + w_thin/2 + w_short/2]
anchors: [hot_anchor, cold_anchor]
beams:
- {from: hot_anchor, to: tip, width: w_thin, name: thin}
- {from: tip, to: bend, width: w_thin, name: bridge}
- {from: bend, to: elbow, width: w_thick, name: thick}
- {from: elbow, to: knee, width: w_thick, name: thick}
- {from: knee, to: cold_anchor, width: w_short, name: short}
heat:
  gap: 2 um
  sources:
  - laser:
      at: [l_leg/2, 0]
      power: 5 mW
      radius: 3 um
