# Thesis section 5.3, table 5.2: the cyclic pick-and-place of a peg into a hole on the 5-DOF
# micro-assembly robot (examples/microassembly_5dof.yaml, its stages 1-3). As in the thesis
# the gripper's own stages (4 and 5) are taken as error-free: the gripper stands at the
# origin of the reference frame (the centre of the stage-3 top at the zero configuration).
# The peg starts at (-10, 10, 0) mm; the pick move turns stage 3 by 90 deg and moves the
# linear stages by (10, 10) mm, bringing the peg nominally under the gripper. Fig. 5.11,
# which shows where the hole is, is not in the text: here the hole sits at (10, -10, 0) mm,
# so that the place move (-10, -10) mm at 90 deg brings it under the held peg.
#
# The thesis finds the pick guaranteed with a lateral gripping tolerance of 0.084 mm and
# the insertion with a tilt tolerance of 4.2 mrad about x and y and 2.2 mrad about z; the
# capture tolerances below are a little larger, so every step passes open loop.
name: peg-in-hole on the 5-DOF micro-assembly robot (thesis 5.3, table 5.2)
model: ../microassembly_5dof.yaml
units: {length: mm, angle: mrad}
tool:
  link: base
  position: [0, 0, 0]
  capture: {type: gripper, lateral: 0.1}
parts:
  peg:
    link: stage3
    position: [-10, 10, 0]
  hole:
    link: stage3
    position: [10, -10, 0]
    capture: {type: hole, clearance: 0.06, chamfer: 0.02, tilt: 5, twist: 3}
steps:
  - {name: move to pick, operation: move, config: [10, 10, "90 deg"], part: peg}
  - {name: pick up, operation: pick, config: [10, 10, "90 deg"], part: peg}
  - {name: move to place, operation: move, config: [-10, -10, "90 deg"], part: hole}
  - {name: insert, operation: insert, config: [-10, -10, "90 deg"], part: peg, into: hole}
monte_carlo: {samples: 2000, seed: 0, distribution: normal}
