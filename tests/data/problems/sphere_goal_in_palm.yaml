# The seed sphere task with its goal sunk into the palm: the sphere's centre 2 cm above the
# palm's top face, so the object intersects the palm box, and the fingers, bent far down to
# reach contacts so low, fail IK or collide. `dexplan inspect --check` lists every failure.
name: sphere_goal_in_palm
description: The seed sphere task with a goal pose inside the palm.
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
  object_pose: {xyz: [0, 0, 0.02], rpy_deg: [180, 0, 0]}
  grasp:
    east:  {direction: [0.9397, 0, 0.3420]}
    north: {direction: [0, -0.9397, 0.3420]}
    west:  {direction: [-0.9397, 0, 0.3420]}
    south: {direction: [0, 0.9397, 0.3420]}
