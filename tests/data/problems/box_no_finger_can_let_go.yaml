# A start grasp that is valid but that no finger can let go: east and west push up on the
# bottom face of the seed box, north and south touch its side faces 3 mm above the bottom
# edge. The four contacts are force closure (the side contacts' friction pulls down against
# the bottom contacts' push), but every three of them lie in a plane nearly parallel to the
# bottom face, so a bottom contact among them cannot resist a torque about the line through
# the other two: no three are force closure. Transfers keep the contacts and a regrasp needs
# three fingers in force closure, so the goal (the seed box task's start) cannot be reached.
name: box_no_finger_can_let_go
description: The seed box held from below by four fingers none of which can let go.
hand: ../../../configs/hands/four_finger_hand.yaml
object:
  shape: box
  size: [0.05, 0.04, 0.03]
start:
  object_pose: {xyz: [0, 0, 0.11]}
  grasp:
    east:  [0.016, 0, -0.015]
    north: [0, 0.02, -0.012]
    west:  [-0.016, 0, -0.015]
    south: [0, -0.02, -0.012]
goal:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp:
    east:  [0.025, 0, -0.005]
    north: [0, 0.02, -0.005]
    west:  [-0.025, 0, -0.005]
    south: [0, -0.02, -0.005]
