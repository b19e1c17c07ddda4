# premo netlist: chevron actuator, 1 beam pair, thesis table 7.3
# written by: premo actuator new chevron
# lengths in um; bare temperature rises in K; see premo.actuator.generators
name: chevron actuator, 1 beam pair, thesis table 7.3
units: {length: um}
material: {E: 169 GPa, nu: 0.22, density: 2330 kg/m^3, alpha: 2.6e-6 /K, k: 130 W/m/K}
thickness: 2 um
elements: 8
parameters: {L: 140, angle: 1 deg, w_beam: 2.5, w_gap: 2.5, w_center: 5, w_anchor: 20, T: 600 K}
nodes:
  left1: [0, 0]
  apex: [L*cos(angle), L*sin(angle)]
  right1: [2*L*cos(angle), 0]
anchors: [left1, right1]
beams:
- {from: left1, to: apex, width: w_beam, temperature_rise: T, name: beam}
- {from: apex, to: right1, width: w_beam, temperature_rise: T, name: beam}
