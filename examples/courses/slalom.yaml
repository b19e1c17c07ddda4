# premo course file: a slalom of four gates on an 8 mm x 4 mm field, passed eastwards,
# alternately high and low (0.6 mm wide gates, 0.8 mm apart in y, 1.6 mm apart in x).
name: slalom
description: four gates, alternately high and low, passed eastwards
field: {width: 8 mm, height: 4 mm}
start: {x: 0.5 mm, y: 1.8 mm, heading: 0 deg}
gates:
  - {name: A, left: [2 mm, 2.5 mm], right: [2 mm, 1.9 mm]}
  - {name: B, left: [3.6 mm, 1.7 mm], right: [3.6 mm, 1.1 mm]}
  - {name: C, left: [5.2 mm, 2.5 mm], right: [5.2 mm, 1.9 mm]}
  - {name: D, left: [6.8 mm, 1.7 mm], right: [6.8 mm, 1.1 mm]}
