# A single chevron beam pair (the netlist example of issue 10).
name: chevron pair
units: {length: um}
material: {E: "169 GPa", nu: 0.22, density: "2330 kg/m^3", alpha: "2.6e-6 /K", k: "130 W/m/K"}
thickness: "2 um"                 # out-of-plane thickness of every beam unless a beam says otherwise
parameters: {L: 140, angle: "1 deg"}
nodes: {a: [0, 0], apex: ["L*cos(angle)", "L*sin(angle)"], b: ["2*L*cos(angle)", 0]}
anchors: [a, b]                   # clamped nodes (all 3 in-plane DOF fixed)
beams:
  - {from: a, to: apex, width: 2, elements: 8, temperature_rise: "600 K"}
  - {from: apex, to: b, width: 2, elements: 8, temperature_rise: "600 K"}
loads: [{node: apex, force: ["0 uN", "0 uN"]}]
springs: []                       # optional: node-to-ground springs (e.g. a load stiffness)
