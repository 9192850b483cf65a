# dexplan test hand, URDF-reference format: coupled_finger.urdf (a distal joint coupled to the
# middle joint by <mimic>), its tip the distal link's 6 mm sphere.
urdf: coupled_finger.urdf
fingers:
  - {name: f, tip_link: distal_link, tip_radius: sphere, tip_length: 0.006}
