# A can stood upright from lying on its side (issue I): the goal is "upright, whatever its
# turn about its own axis, in any grasp", a goal region with a free axis and no goal grasp.
# The start contacts are written in the world frame, as directions from the can's centre
# (docs/problem-format.md). The can is 5 cm across and 7 cm tall, in the seed hand.
name: can_upright
description: Stand a 5 x 7 cm can upright from lying on its side, any turn about its axis, any grasp.
hand: ../hands/four_finger_hand.yaml
object:
  shape: cylinder
  radius: 0.025
  height: 0.07
  segments: 32
start:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [0, 90, 0]}   # the can's axis along world x
  grasp:
    east:  {direction: [1, 0, -0.14], frame: world}      # on the end caps
    west:  {direction: [-1, 0, -0.14], frame: world}
    north: {direction: [0, 0.978, -0.208], frame: world}  # on the side, 12 deg below the axis
    south: {direction: [0, -0.978, -0.208], frame: world}
goal:
  object_pose: {xyz: [0, 0, 0.085]}                      # upright: the can's axis along world z
  region: {free_axis: [0, 0, 1]}                         # any turn about its own axis
