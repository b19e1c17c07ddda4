# The Puma 560 of thesis table 6.2 (mm) before calibration: every joint axis known to
# +/- 0.002 per component and every axis point to +/- 0.5 mm (the priors of premo calibrate),
# and a tool point 100 mm off the wrist centre, so that the wrist joints move it.
name: Puma 560, uncalibrated screws
units: {length: mm, angle: rad}
joints:
  - {name: theta1, type: revolute, axis: [0, 0, 1], axis_tol: 0.002, point: [0, 0, 0],
     point_tol: 0.5}
  - {name: theta2, type: revolute, axis: [-1, 0, 0], axis_tol: 0.002, point: [-149.09, 0, 0],
     point_tol: 0.5}
  - {name: theta3, type: revolute, axis: [-1, 0, 0], axis_tol: 0.002,
     point: [-149.09, 431.85, 0], point_tol: 0.5}
  - {name: theta4, type: revolute, axis: [0, 0, 1], axis_tol: 0.002,
     point: [-149.09, 411.52, 433], point_tol: 0.5}
  - {name: theta5, type: revolute, axis: [-1, 0, 0], axis_tol: 0.002,
     point: [-149.09, 411.52, 433], point_tol: 0.5}
  - {name: theta6, type: revolute, axis: [0, 0, 1], axis_tol: 0.002,
     point: [-149.09, 411.52, 433], point_tol: 0.5}
tool:
  point: [-149.09, 511.52, 433]
