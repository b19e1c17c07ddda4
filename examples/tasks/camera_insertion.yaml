# A task where open loop fails and the camera rescues it: the peg of peg_in_hole.yaml goes
# into a tight hole (20 um diametral clearance, no chamfer: +/- 10 um laterally), picked by
# a vacuum tip. The robot's open-loop error is about +/- 41 um, and calibration does not
# help: the joint-value errors (repeatability) are random, and stage 3's +/- 1 mrad moves
# the hole by about 14 um at its 14 mm radius. A 4 um top camera sees the lateral error
# and the linear stages 1 and 2 correct it; what is left is the camera's +/- 4 um and the
# stages' own +/- 1 um.
name: tight insertion with a top camera (micro-assembly robot, thesis 5.3)
model: ../microassembly_5dof.yaml
units: {length: mm, angle: mrad}
tool:
  link: base
  position: [0, 0, 0]
  capture: {type: vacuum, radius: "80 um"}
parts:
  peg:
    link: stage3
    position: [-10, 10, 0]
    position_tol: [0.002, 0.002, 0]
    grasp: {position_tol: [0.001, 0.001, 0]}
  hole:
    link: stage3
    position: [10, -10, 0]
    capture: {type: hole, clearance: "20 um", tilt: 5, twist: 3}
steps:
  - {name: pick up, operation: pick, config: [10, 10, "90 deg"], part: peg}
  - {name: insert, operation: insert, config: [-10, -10, "90 deg"], part: peg, into: hole}
sensing:
  camera: {resolution: "4 um", field_of_view: "1 mm", correction: [stage1, stage2]}
  calibration: {length: "1 um", angle: "0.01 mrad"}
monte_carlo: {samples: 2000, seed: 1}
