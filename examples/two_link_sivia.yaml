# The planar two-link arm of thesis sections 6.1 and 6.3.1 (table 6.1, figs 6.2-6.4), for
# set inversion: both link lengths 1 +/- 0.001, shared by the second joint and the tool.
#   premo design inverse examples/two_link_sivia.yaml --unknowns "theta1=0:1.5707963267948966,theta2=-1.5707963267948966:1.5707963267948966" --target "x=1.39:1.41,y=1.19:1.21" --eps 0.0017453292519943296
name: two-link arm, uncertain links (thesis 6.3.1)
units: {length: unit, angle: rad}
parameters:
  l1: {nominal: 1, tol: 0.001}
  l2: {nominal: 1, tol: 0.001}
joints:
  - {name: theta1, type: revolute, axis: [0, 0, 1], point: [0, 0, 0]}
  - {name: theta2, type: revolute, axis: [0, 0, 1], point: [l1, 0, 0]}
tool:
  point: ["l1 + l2", 0, 0]
