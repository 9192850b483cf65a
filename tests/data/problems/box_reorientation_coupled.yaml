# The seed task box_reorientation (configs/problems/box_reorientation.yaml) with the coupled-joint test hand (four_finger_coupled.yaml).
# The contacts are the seed's.
# Seed task 2 (Table II): reorient a box with flat faces and sharp edges by pi/2 about a
# horizontal axis (the world x axis): its 4 cm side turns from horizontal to vertical.
#
# How the grasps were chosen. Each fingertip presses the middle of the box side facing its
# finger base, 5 mm below the box centre; the centre is 8.5 cm above the palm. The distal
# links then point inwards and about 24 deg upwards, i.e. within 24 deg of the inward face
# normal, inside the friction cone (mu = 0.8, half-angle 38.7 deg); the joint angles are
# about -13/79 deg (east, west) and -8/75 deg (north, south), inside the limits; the links
# keep 5.7 mm from the box outside the fingertip stretch. Two pairs of opposing contacts on
# four side faces are force closure with mu = 0.8: eps_L1 (8 cone edges, rho = half the
# box diagonal) is 0.334 at the start and 0.278 at the goal, computed with qhull.
# At the goal the east and west fingertips are at the same world points, and the north and
# south ones 5 mm closer to the centre (the box is 3 cm thick along y after its turn); in
# the object frame the north and south fingers touch the box's z faces instead of its y faces.
name: box_reorientation_coupled
description: Turn a 5 x 4 x 3 cm box by pi/2 about a horizontal axis (seed paper, Table II).
hand: ../hands/four_finger_coupled.yaml
object:
  shape: box
  size: [0.05, 0.04, 0.03]
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp:
    east:  [0.025, 0, -0.005]
    north: [0, 0.02, -0.005]
    west:  [-0.025, 0, -0.005]
    south: [0, -0.02, -0.005]
goal:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [90, 0, 0]}
  grasp:                 # world points (+-0.025, 0, 0.08) and (0, +-0.015, 0.08)
    east:  [0.025, -0.005, 0]
    north: [0, -0.005, -0.015]
    west:  [-0.025, -0.005, 0]
    south: [0, -0.005, 0.015]
