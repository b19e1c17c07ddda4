# The 3-DOF PPR precision stage of thesis section 6.3.2 (eqs. 6.8-6.10), for tolerance
# allocation: the x axis misaligned by dvy along y, the y axis by dvx along x, and the
# rotary axis displaced by dq along both x and y. The misalignments are plain direction
# components (the thesis writes them "in um"; they are of order 1e-6 per unit length).
# The nominal values are exact here: `premo design tolerances` replaces the boxes of the
# parameters it allocates.
name: PPR precision stage (thesis 6.3.2)
units: {length: mm, angle: deg}
parameters:
  dvx: 0                     # misalignment of the y axis along x (direction component)
  dvy: 0                     # misalignment of the x axis along y (direction component)
  dq: "0 um"                 # offset of the rotary axis along x and y
joints:
  - name: x
    type: prismatic
    axis: [1, dvy, 0]
  - name: y
    type: prismatic
    axis: [dvx, 1, 0]
  - name: theta
    type: revolute
    axis: [0, 0, 1]
    point: [dq, dq, 0]
tool:
  point: [10, 0, 0]          # the initial point p_i
configs:
  - [200, 400, 45]           # the final joint values (d_x, d_y, theta)
