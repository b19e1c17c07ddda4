# Thesis section 5.1, figs 5.2-5.3: a single revolute joint with a +/- 2 deg joint error,
# link tip at (1, 0, 0) at the zero configuration, nominal angles 10 to 90 deg.
name: revolute joint, +/- 2 deg angle error (thesis 5.1)
units: {length: unit, angle: deg}
joints:
  - name: theta
    type: revolute
    axis: [0, 0, 1]
    point: [0, 0, 0]
    value_tol: 2
tool:
  point: [1, 0, 0]
configs: [[10], [20], [30], [40], [50], [60], [70], [80], [90]]
