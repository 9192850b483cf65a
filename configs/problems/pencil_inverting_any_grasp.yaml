# The seed task pencil_inverting.yaml with its goal grasp left out (issue I): any valid grasp at the
# goal pose is a goal; the planner samples goal configurations and the plan ends in the
# grasp it reached (docs/problem-format.md, "Goals").
# Seed task 3 (Table III): invert a pencil, i.e. turn it end over end by pi about a
# horizontal axis. The pencil is 16 cm long and lies along the palm diagonal, 8.5 cm above
# the palm: turned upright about its centre it would reach 0.5 cm below the palm top, so the
# object must also translate (upwards) on the way, which "object path first" methods miss.
#
# Object frame: the pencil's axis is z (sharpened end at +z), two of its hexagonal flats face
# +-y. Start pose: z along the world diagonal (1, 1, 0)/sqrt(2), y towards north-west.
# How the grasps were chosen. The north and west fingers press the north-west flat, the east
# and south fingers the south-east flat, each at the point of the pencil axis nearest to its
# finger base (3.5 cm from the centre): two opposing pinches 7 cm apart, force closure with
# mu = 0.8 (eps_L1 = 0.054 with 8 cone edges and rho = 8.8 cm, computed with qhull: small,
# because torques about the pencil axis have only the 6 mm half-width as lever). Each finger reaches its contact with an abduction of about 14 deg and flexions of
# about -13 and 67 deg, inside the limits; the links keep 3 mm from the pencil outside the
# fingertip stretch and 6.7 mm from each other.
# Goal: the start pose turned by pi about the horizontal axis (-1, 1, 0)/sqrt(2) (the flats'
# normal), which reverses the pencil; the fingertips are at the same world points, so in the
# object frame each finger holds the spot its neighbour held at the start.
name: pencil_inverting_any_grasp
description: Turn a 16 cm hexagonal pencil end over end (seed paper, Table III), ending in any grasp (no goal grasp).
hand: ../hands/four_finger_hand.yaml
object:
  shape: pencil
  length: 0.16           # end to end, including the sharpened tip
  width: 0.012           # across flats
  tip_length: 0.025      # the +z end is a hexagonal pyramid this tall
start:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [0, 90, 45]}
  grasp:
    north: [0, 0.006, 0.035]
    west:  [0, 0.006, -0.035]
    east:  [0, -0.006, 0.035]
    south: [0, -0.006, -0.035]
goal:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [0, -90, 45]}
