# Converted by premo model from-urdf from examples/urdf/micro_scara.urdf, base_link to tool.
# Screws at the zero configuration in the base frame; lengths m, angles rad.
name: micro_scara (base_link to tool)
description: converted from micro_scara.urdf by premo model from-urdf
units:
  length: m
  angle: rad
joints:
- name: shoulder
  type: revolute
  axis: [0, 0, 1]
  point: [0, 0, 0.05]
  limits: [-2, 2]
  value_tol: 0.005 deg
  axis_tol: 0.0002
  point_tol: 2 um
- name: elbow
  type: revolute
  axis: [0, 0, 1]
  point: [0.06, 0, 0.05]
  limits: [-2.5, 2.5]
  value_tol: 0.005 deg
  axis_tol: 0.0002
  point_tol: 5 um
- name: quill_joint
  type: prismatic
  axis: [0, 0, -1]
  limits: [0, 0.02]
  value_tol: 2 um
  axis_tol: 0.0005
- name: wrist_joint
  type: revolute
  axis: [0, 0, -1]
  point: [0.105, 0, 0.05]
  value_tol: 0.02 deg
  axis_tol: 0.0002
  point_tol: 5 um
tool:
  point: [0.105, 0, 0.038000000000000006]
  rotation:
  - [1, 0, 0]
  - [0, -1, 0]
  - [0, 0, -1]
  point_tol: 5 um
