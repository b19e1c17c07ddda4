# Thesis section 6.3.3, table 6.2: the Puma 560 in its zero-reference position, joint axes
# omega_i through points q_i in the space frame (mm). The tool point is the wrist centre,
# which only joints 1-3 move.
#
# The geometry is exact. The joint errors of joints 1-3 are the allowed encoder errors the
# thesis finds for most configurations (table 6.3, +/- 0.0873 mrad, for a 100 um accuracy);
# joints 4-6 are exact. The configurations are the thesis's 27 task positions (theta1-major),
# wrist joints at 0.
name: Puma 560, wrist centre (thesis table 6.2)
units: {length: mm, angle: rad}
joints:
  - {name: theta1, type: revolute, axis: [0, 0, 1], point: [0, 0, 0], value_tol: "0.0873 mrad"}
  - {name: theta2, type: revolute, axis: [-1, 0, 0], point: [-149.09, 0, 0],
     value_tol: "0.0873 mrad"}
  - {name: theta3, type: revolute, axis: [-1, 0, 0], point: [-149.09, 431.85, 0],
     value_tol: "0.0873 mrad"}
  - {name: theta4, type: revolute, axis: [0, 0, 1], point: [-149.09, 411.52, 433]}
  - {name: theta5, type: revolute, axis: [-1, 0, 0], point: [-149.09, 411.52, 433]}
  - {name: theta6, type: revolute, axis: [0, 0, 1], point: [-149.09, 411.52, 433]}
tool:
  point: [-149.09, 411.52, 433]
configs:
  - [0, "-pi/4", "pi/2", 0, 0, 0]
  - [0, "-pi/4", "3*pi/4", 0, 0, 0]
  - [0, "-pi/4", "pi", 0, 0, 0]
  - [0, 0, "pi/2", 0, 0, 0]
  - [0, 0, "3*pi/4", 0, 0, 0]
  - [0, 0, "pi", 0, 0, 0]
  - [0, "pi/4", "pi/2", 0, 0, 0]
  - [0, "pi/4", "3*pi/4", 0, 0, 0]
  - [0, "pi/4", "pi", 0, 0, 0]
  - ["-pi/4", "-pi/4", "pi/2", 0, 0, 0]
  - ["-pi/4", "-pi/4", "3*pi/4", 0, 0, 0]
  - ["-pi/4", "-pi/4", "pi", 0, 0, 0]
  - ["-pi/4", 0, "pi/2", 0, 0, 0]
  - ["-pi/4", 0, "3*pi/4", 0, 0, 0]
  - ["-pi/4", 0, "pi", 0, 0, 0]
  - ["-pi/4", "pi/4", "pi/2", 0, 0, 0]
  - ["-pi/4", "pi/4", "3*pi/4", 0, 0, 0]
  - ["-pi/4", "pi/4", "pi", 0, 0, 0]
  - ["-pi/2", "-pi/4", "pi/2", 0, 0, 0]
  - ["-pi/2", "-pi/4", "3*pi/4", 0, 0, 0]
  - ["-pi/2", "-pi/4", "pi", 0, 0, 0]
  - ["-pi/2", 0, "pi/2", 0, 0, 0]
  - ["-pi/2", 0, "3*pi/4", 0, 0, 0]
  - ["-pi/2", 0, "pi", 0, 0, 0]
  - ["-pi/2", "pi/4", "pi/2", 0, 0, 0]
  - ["-pi/2", "pi/4", "3*pi/4", 0, 0, 0]
  - ["-pi/2", "pi/4", "pi", 0, 0, 0]
