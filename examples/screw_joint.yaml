# Thesis section 5.4, table 5.3: one screw (helical) joint with uncertain axis, axis point and
# pitch, link tip p0 = (1, 0, 0), turned from 10 to 90 deg in exact 10 deg steps.
# Pitch is in length per radian; its nominal value is 0 (table 5.3 gives [h] = +/- 0.01).
name: screw joint, method 1 vs method 2 (thesis 5.4)
units: {length: unit, angle: deg}
joints:
  - name: theta
    type: helical
    axis: [[-0.01, 0.01], [-0.01, 0.01], 1]
    point: [0, 0, 0]
    point_tol: 0.01
    pitch: [-0.01, 0.01]
tool:
  point: [1, 0, 0]
configs: [[10], [20], [30], [40], [50], [60], [70], [80], [90]]
