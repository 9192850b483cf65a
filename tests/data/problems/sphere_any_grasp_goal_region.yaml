# The sphere task (configs/problems/sphere_reorientation.yaml) with the goal as a person
# states it: the ball turned by pi about x, to within 10 degrees and 5 mm, with any grasp
# (no goal.grasp: the planner chooses the final grasp). docs/problem-format.md, "Goal
# regions"; tests/apps/inspect_command_test.cc.
name: sphere_any_grasp_goal_region
description: Turn the 7 cm ball by pi about x, to 10 degrees and 5 mm, ending in any grasp.
hand: ../../../configs/hands/four_finger_hand.yaml
object:
  shape: sphere
  radius: 0.035
  subdivisions: 3
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp:
    east:  {direction: [0.9397, 0, -0.3420]}
    north: {direction: [0, 0.9397, -0.3420]}
    west:  {direction: [-0.9397, 0, -0.3420]}
    south: {direction: [0, -0.9397, -0.3420]}
goal:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}
  region: {position: 0.005, orientation_deg: 10}
