# Bad input for tests: references a URDF whose finger has a prismatic joint.
urdf: prismatic_hand.urdf
fingers:
  - {name: f, tip_link: f_tip}
