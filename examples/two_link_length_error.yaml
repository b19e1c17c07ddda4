# Thesis section 5.1, figs 5.4-5.5: planar two-link arm, link lengths 1 unit with +/- 4 %
# error; joint 2 turns in exact 20 deg steps with joint 1 at rest.
#
# In the POE form the link lengths appear as the position of joint 2 (l1) and of the tip
# (l1 + l2). Both are boxes here, so the model's parameter box is a superset of the arms
# with l1, l2 in [0.96, 1.04] (it also holds tip positions with l2 up to +/- 0.12): bounds
# of this model enclose the thesis's case. The thesis does not state the range of the steps;
# 0 to 180 deg is used.
name: two-link arm, +/- 4 % link lengths (thesis 5.1)
units: {length: unit, angle: deg}
joints:
  - name: theta1
    type: revolute
    axis: [0, 0, 1]
    point: [0, 0, 0]
  - name: theta2
    type: revolute
    axis: [0, 0, 1]
    point: [1, 0, 0]
    point_tol: [0.04, 0, 0]
tool:
  point: [2, 0, 0]
  point_tol: [0.08, 0, 0]
configs:
  - [0, 0]
  - [0, 20]
  - [0, 40]
  - [0, 60]
  - [0, 80]
  - [0, 100]
  - [0, 120]
  - [0, 140]
  - [0, 160]
  - [0, 180]
