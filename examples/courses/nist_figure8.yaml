# premo course file: a figure-8 through gates 1-4, after the NIST Mobile Microrobotics
# Challenge's mobility course (thesis appendix E: "traverse a planar figure-8 course ... via
# gates 1 to 4", for agents of at most 500 um, on a playing field of a few millimetres).
#
# The thesis shows the arena only as a drawing (fig. E.1) without numbers; the dimensions
# below are premo's assumptions, documented in docs/guide-agent-control.md:
# - field 6 mm x 5 mm, origin at its lower-left corner (the challenge's "4 mm playing field"
#   plus room for the loops of an agent that turns tighter only one way);
# - two lobes of 0.9 mm radius centred at (3, 3.6) mm and (3, 1.4) mm, crossing at the
#   centre of the field; the upper lobe is driven counter-clockwise, the lower clockwise;
# - gates 0.6 mm wide (a 500 um agent fits through) across the track at the outer sides
#   of the lobes; the agent starts at the crossing, heading north-east.
name: nist-figure8
description: figure-8 through gates 1-4 (NIST mobility challenge, thesis app. E)
field: {width: 6 mm, height: 5 mm}
start: {x: 3 mm, y: 2.5 mm, heading: 45 deg}
gates:
  - {name: "1", left: [3.6 mm, 3.6 mm], right: [4.2 mm, 3.6 mm]}   # upper lobe, going north
  - {name: "2", left: [2.4 mm, 3.6 mm], right: [1.8 mm, 3.6 mm]}   # upper lobe, going south
  - {name: "3", left: [4.2 mm, 1.4 mm], right: [3.6 mm, 1.4 mm]}   # lower lobe, going south
  - {name: "4", left: [1.8 mm, 1.4 mm], right: [2.4 mm, 1.4 mm]}   # lower lobe, going north
