# premo netlist: chevron actuator, 4 beam pairs, thesis table 7.3
# written by: premo actuator new chevron
# lengths in um; bare temperature rises in K; see premo.actuator.generators
name: chevron actuator, 4 beam pairs, thesis table 7.3
units: {length: um}
material: {E: 169 GPa, nu: 0.22, density: 2330 kg/m^3, alpha: 2.6e-6 /K, k: 130 W/m/K}
thickness: 2 um
elements: 8
parameters: {L: 140, angle: 1 deg, w_beam: 2.5, w_gap: 2.5, w_center: 5, w_anchor: 20, T: 600 K}
nodes:
  left1: [0, 0]
  apex: [L*cos(angle), L*sin(angle)]
  right1: [2*L*cos(angle), 0]
  left2: [0, 1*(w_beam + w_gap)]
  apex2: [L*cos(angle), 1*(w_beam + w_gap) + L*sin(angle)]
  right2: [2*L*cos(angle), 1*(w_beam + w_gap)]
  left3: [0, 2*(w_beam + w_gap)]
  apex3: [L*cos(angle), 2*(w_beam + w_gap) + L*sin(angle)]
  right3: [2*L*cos(angle), 2*(w_beam + w_gap)]
  left4: [0, 3*(w_beam + w_gap)]
  apex4: [L*cos(angle), 3*(w_beam + w_gap) + L*sin(angle)]
  right4: [2*L*cos(angle), 3*(w_beam + w_gap)]
anchors: [left1, right1, left2, right2, left3, right3, left4, right4]
beams:
- {from: left1, to: apex, width: w_beam, temperature_rise: T, name: beam}
- {from: apex, to: right1, width: w_beam, temperature_rise: T, name: beam}
- {from: left2, to: apex2, width: w_beam, temperature_rise: T, name: beam}
- {from: apex2, to: right2, width: w_beam, temperature_rise: T, name: beam}
- {from: left3, to: apex3, width: w_beam, temperature_rise: T, name: beam}
- {from: apex3, to: right3, width: w_beam, temperature_rise: T, name: beam}
- {from: left4, to: apex4, width: w_beam, temperature_rise: T, name: beam}
- {from: apex4, to: right4, width: w_beam, temperature_rise: T, name: beam}
- {from: apex, to: apex2, width: w_center, elements: 2, temperature_rise: T, name: shuttle}
- {from: apex2, to: apex3, width: w_center, elements: 2, temperature_rise: T, name: shuttle}
- {from: apex3, to: apex4, width: w_center, elements: 2, temperature_rise: T, name: shuttle}
