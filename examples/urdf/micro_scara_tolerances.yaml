# Tolerances for micro_scara.urdf (premo model from-urdf --tolerances): encoders of
# 0.005 deg on every revolute joint, axes and axis points from the assembly, a 2 um
# quill encoder, 5 um on the tool point. Later rules override earlier ones.
joints:
  - {type: revolute, value_tol: "0.005 deg", axis_tol: 0.0002, point_tol: "5 um"}
  - {name: shoulder, point_tol: "2 um"}
  - {type: prismatic, value_tol: "2 um", axis_tol: 0.0005}
  - {glob: "wrist*", value_tol: "0.02 deg"}
tool:
  point_tol: "5 um"
