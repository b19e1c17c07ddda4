# The Puma 560 of examples/puma560.yaml (thesis table 6.2, mm) with its links of steel at
# 20 degC +/- 5 K: one shared temperature scales every link vector, so every axis point and
# the wrist centre scale by (1 + 11.5e-6 /K * dT). The joints are exact here, so that the
# bounds show what the temperature alone does; premo analyze examples/puma560.yaml gives
# the encoders' share (table 6.3's +/- 0.0873 mrad).
name: Puma 560, steel links at 20 degC +/- 5 K
units: {length: mm, angle: rad}
thermal:
  reference: 20 degC               # the temperature at which the lengths below hold
  temperature: [15 degC, 25 degC]  # the machine's temperature, shared by every link
  materials: {steel: 11.5e-6 /K}
  links: {base: steel, theta1: steel, theta2: steel, theta3: steel, theta4: steel,
          theta5: steel, theta6: steel}
joints:
  - {name: theta1, type: revolute, axis: [0, 0, 1], point: [0, 0, 0]}
  - {name: theta2, type: revolute, axis: [-1, 0, 0], point: [-149.09, 0, 0]}
  - {name: theta3, type: revolute, axis: [-1, 0, 0], point: [-149.09, 431.85, 0]}
  - {name: theta4, type: revolute, axis: [0, 0, 1], point: [-149.09, 411.52, 433]}
  - {name: theta5, type: revolute, axis: [-1, 0, 0], point: [-149.09, 411.52, 433]}
  - {name: theta6, type: revolute, axis: [0, 0, 1], point: [-149.09, 411.52, 433]}
tool:
  point: [-149.09, 411.52, 433]
configs:                           # the thesis's 27 task positions (theta1-major)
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
