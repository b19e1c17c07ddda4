name: loaded planar arm
description: >-
  A two-link arm in a vertical plane holding a 2 kg part: the shoulder's harmonic drive gives
  way under the load (compliance under load, docs/model-format.md); the elbow is taken as rigid.
units: {length: mm, angle: deg}
joints:
  - {name: shoulder, type: revolute, axis: [0, 0, 1], point: [0, 0, 0], value_tol: 0.01,
     stiffness: ["700 N*m/rad", "900 N*m/rad"], limits: [0, 60]}
  - {name: elbow, type: revolute, axis: [0, 0, 1], point: [300, 0, 0], point_tol: 0.02,
     value_tol: 0.01, limits: [-30, 60]}
tool: {point: [550, 0, 0], point_tol: 0.02}
payload:
  force: [["-2 N", "2 N"], ["-21 N", "-19 N"], "0 N"]
configs:
  - [10, 20]
  - [45, -15]
