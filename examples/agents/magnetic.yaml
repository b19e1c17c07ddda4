# premo magnetic agent file: the NIST-challenge micro-agent of thesis section 7.7.2.
#
# The thesis gives the two magnets (an NdFeB cube of 500 um side; an NdFeB cylinder 1.5 mm
# across and 1 mm high on the tip of the xy-theta stage). The remanence is a typical value
# for sintered NdFeB (N35-N42); the arena thickness, the friction and the contact's viscous
# drag are chosen for premo, the thesis states none of them. The mass is the cube's volume
# times 7.5 g/cm^3.
name: nist-magnetic
arrangement: vertical        # vertical | horizontal poles (premo agent magnetic --arrangement)
agent:
  side: 500 um
  remanence: 1.3 T
  mass: 0.94 mg
driver:
  diameter: 1.5 mm
  height: 1 mm
  remanence: 1.3 T
arena:
  thickness: 0.5 mm          # from the driver's top face to the agent's bottom face
  size: 20 mm                # side of the square arena, centred on the stage origin
contact:
  static_friction: 0.1
  kinetic_friction: 0.08
  drag: 0.05 N*s/m           # lumped viscous drag of the sliding contact
