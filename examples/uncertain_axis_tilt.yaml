# Thesis section 5.2, fig 5.6: a revolute joint whose axis is tilted by up to +/- 8 deg about
# x and about y; link tip at (1, 0, 0), nominal angles 10 to 90 deg.
#
# A tilt by a about x and b about y gives the direction (tan b, -tan a, 1) before
# normalisation, so the axis box is [-t, t] x [-t, t] x 1 with t = tan(8 deg) = 0.1405408...,
# written rounded up.
name: revolute joint, axis tilted up to 8 deg (thesis 5.2)
units: {length: unit, angle: deg}
joints:
  - name: theta
    type: revolute
    axis: [0, 0, 1]
    axis_tol: [0.140541, 0.140541, 0]
    point: [0, 0, 0]
tool:
  point: [1, 0, 0]
configs: [[10], [20], [30], [40], [50], [60], [70], [80], [90]]
