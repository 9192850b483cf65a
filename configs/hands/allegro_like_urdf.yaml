# The Allegro-Hand-V4-like hand (issue H) in the URDF-reference format: allegro_like.urdf,
# mounted palm up as configs/hands/allegro_like.yaml is. The two are the same hand (the same
# kinematics, limits, capsules and fingertip spheres; tests/core/hand_loader_test.cc checks
# it); where the numbers come from is said in allegro_like.yaml.
name: allegro_like
urdf: allegro_like.urdf
root_link: palm                          # its collision box is the palm box
# As allegro_like.yaml (ours): hand z -> world +x, hand -x -> world +z (palm up), palm face
# at world z = 0.
palm_pose: {xyz: [0, 0, -0.012], rpy_deg: [0, 90, 0]}
fingers:
  # The tip links sit at the fingertip spheres' centres; their one <sphere> (radius 12 mm,
  # published) is the fingertip. Tip length about the radius, as in the native file.
  - {name: index, tip_link: index_tip, tip_radius: sphere, tip_length: 0.012}
  - {name: middle, tip_link: middle_tip, tip_radius: sphere, tip_length: 0.012}
  - {name: ring, tip_link: ring_tip, tip_radius: sphere, tip_length: 0.012}
  - {name: thumb, tip_link: thumb_tip, tip_radius: sphere, tip_length: 0.012}
