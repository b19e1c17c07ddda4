# The XY-theta sample stage of the thesis's micro-assembly system with its fixture stack-up
# (thesis section 5.5, tables 5.4-5.5, eq. 5.5). premo's default model.
#
# Section 5.5 analyses the clearances of three fastened plate interfaces only: the joints are
# taken as exact, and the end-effector point p0 = (3.82, 3.11, 0) mm is the mean of the
# measured end-effector positions at a fixed encoder position, which is the zero
# configuration here. Joint errors of such a PPR stage are in examples/microassembly_5dof.yaml.
#
# Fixture placement: the thesis composes the three error transforms I1 I2 I3 in the order
# base plate / table, x-axis / y-axis, plate-b / plate-a. The x-axis / y-axis interface sits
# between the x and y stages; plate-b / plate-a is taken to mount the rotary stage on the
# y stage (the thesis shows it only in a figure). At the zero configuration the placement does
# not change the result.
name: XY-theta stage, fixture stack-up (thesis 5.5)
description: >-
  PPR sample stage; error transforms of three fastened plate interfaces
  (hole/screw clearance and threaded-hole tolerance), thesis tables 5.4-5.5.
units: {length: mm, angle: deg}
joints:
  - name: x
    type: prismatic
    axis: [1, 0, 0]
  - name: y
    type: prismatic
    axis: [0, 1, 0]
  - name: theta
    type: revolute
    axis: [0, 0, 1]
    point: [0, 0, 0]
tool:
  point: [3.82, 3.11, 0]
fixtures:                     # table 5.4: 2 r_h, 2 r_s, delta_t, l, q (mm)
  - name: base plate / table
    at: base
    hole_diameter: 6.80
    screw_diameter: 6.33
    thread_tol: 0.15
    span: 152.40
    center: [1.731, 1.221, 0.0]
  - name: x-axis / y-axis
    at: after:x
    hole_diameter: 3.60
    screw_diameter: 3.00
    thread_tol: 0.10
    span: 89.10
    center: [1.731, 0.121, 0.0]
  - name: plate-b / plate-a
    at: after:y
    hole_diameter: 6.87
    screw_diameter: 6.33
    thread_tol: 0.15
    span: 113.59
    center: [0.231, 0.121, 0.0]
configs:
  - [0, 0, 0]
