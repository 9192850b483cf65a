# Bad input for tests: the URDF file does not exist.
urdf: no_such_hand.urdf
fingers:
  - {name: f, tip_link: f_tip}
