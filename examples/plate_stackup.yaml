# The fixture stack-up of thesis section 5.5 on its own: three fastened plate interfaces and
# no joints (tables 5.4-5.5, eq. 5.5). Section 5.5 analyses exactly this: the clearances of
# the plates, with the stage's joints taken as exact at a fixed encoder position.
#
# The error transforms compose in the thesis's order I1 I2 I3 (base plate / table, x-axis /
# y-axis, plate-b / plate-a), all before the tool point p0 = (3.82, 3.11, 0) mm. The same
# plates on the XY-theta stage with its joints are examples/fixture_stackup.yaml; at its zero
# configuration both give the same bound.
name: plate stack-up, fixtures alone (thesis 5.5)
units: {length: mm, angle: deg}
joints: []
tool:
  point: [3.82, 3.11, 0]
fixtures:                     # table 5.4: 2 r_h, 2 r_s, delta_t, l, q (mm)
  - name: base plate / table
    at: base
    hole_diameter: 6.80
    screw_diameter: 6.33
    thread_tol: 0.15
    span: 152.40
    center: [1.731, 1.221, 0.0]
  - name: x-axis / y-axis
    at: base
    hole_diameter: 3.60
    screw_diameter: 3.00
    thread_tol: 0.10
    span: 89.10
    center: [1.731, 0.121, 0.0]
  - name: plate-b / plate-a
    at: base
    hole_diameter: 6.87
    screw_diameter: 6.33
    thread_tol: 0.15
    span: 113.59
    center: [0.231, 0.121, 0.0]
configs:                      # a chain without joints has one configuration, the empty one
  - []
