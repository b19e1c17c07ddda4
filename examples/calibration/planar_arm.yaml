# A planar two-link arm before calibration: the elbow axis point and the tool point are
# known to +/- 0.5 mm in the plane (the priors of premo calibrate); the base joint is exact.
name: planar arm, uncalibrated
units: {length: mm, angle: deg}
joints:
  - {name: shoulder, type: revolute, axis: [0, 0, 1], point: [0, 0, 0]}
  - {name: elbow, type: revolute, axis: [0, 0, 1], point: [100, 0, 0], point_tol: [0.5, 0.5, 0]}
tool:
  point: [180, 0, 0]
  point_tol: [0.5, 0.5, 0]
