# Thesis section 5.3, table 5.1: the 5-DOF micro-assembly robot. As in the thesis, only its
# stages 1-3 (PPR: x, y and the rotary stage that carries the peg and the hole) are
# analysed; stages 4 (z, prismatic) and 5 (rotation about x) move the gripper, whose errors
# the thesis argues are much smaller. Their table 5.1 parameters, for reference:
#   stage 4: prismatic, axis [[-0.001, 0.001], [-0.001, 0.001], [0.999999, 1.0]], +/- 1e-3 mm
#   stage 5: revolute, axis [[0.999999, 1.0], [-0.001, 0.001], [-0.001, 0.001]],
#            point [0, [-0.02, 0.02], [-0.02, 0.02]] mm, +/- 1e-3 rad
# Table 5.1 prints the joint displacement error as [-10^-3, 10^3]; it is read as +/- 1e-3.
#
# The reference frame is at the centre of the stage-3 top. The pick move turns stage 3 by
# 90 deg and moves the linear stages by (10, 10) mm so that the peg comes nominally to the
# origin; the peg therefore starts at (-10, 10, 0) mm (fig. 5.11 itself is not in the text).
name: micro-assembly robot, stages 1-3 (thesis 5.3)
units: {length: mm, angle: rad}
joints:
  - name: stage1
    type: prismatic
    axis: [[0.999999, 1.0], [-0.001, 0.001], [-0.001, 0.001]]
    value_tol: 0.001
  - name: stage2
    type: prismatic
    axis: [[-0.001, 0.001], [0.999999, 1.0], [-0.001, 0.001]]
    value_tol: 0.001
  - name: stage3
    type: revolute
    axis: [[-0.001, 0.001], [-0.001, 0.001], [0.999999, 1.0]]
    point: [[-0.01, 0.01], [-0.01, 0.01], 0.0]
    value_tol: 0.001
tool:
  point: [-10, 10, 0]
configs:
  - [0, 0, 0]
  - [10, 10, "90 deg"]
