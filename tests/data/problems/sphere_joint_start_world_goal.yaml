# The sphere task (configs/problems/sphere_reorientation.yaml) as a robot and a person would
# state it: the start by the fingers' joint angles, the goal contacts in the world frame
# (docs/problem-format.md). tests/core/problem_test.cc checks that it gives the seed's
# problem: the start contacts to within the mesh's chord error, the goal contacts as well.
#
# Start: the joint angles (abduction, proximal, distal; rad) put every fingertip on the
# analytic sphere 20 degrees below its equator, facing its base, as the seed's IK does:
# proximal -24.654 deg, distal 96.312 deg (planar two-link IK, links 5 and 4 cm, the
# proximal joint 1.5 cm above the palm, the ball's centre 8.5 cm above the palm centre and
# 5 cm from each finger base). Each contact is the closest mesh point to its fingertip.
# Goal: the ball turned by pi about x, the fingertips on the same world points as at the
# start: east and west as world points on the analytic sphere, north and south as world
# directions from the centre (exactly the seed's radial contacts).
name: sphere_joint_start_world_goal
description: The sphere task with a start given by joint angles and world-frame goal contacts.
hand: ../../../configs/hands/four_finger_hand.yaml
object:
  shape: sphere
  radius: 0.035
  subdivisions: 3
start:
  object_pose: {xyz: [0, 0, 0.085]}
  q:
    east:  [0, -0.4302996733422076, 1.680956439215894]
    north: [0, -0.4302996733422076, 1.680956439215894]
    west:  [0, -0.4302996733422076, 1.680956439215894]
    south: [0, -0.4302996733422076, 1.680956439215894]
goal:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}
  grasp:
    east:  {point: [0.0328894985199726, 0, 0.07303000053864997], frame: world}
    north: {direction: [0, 0.9397, -0.3420], frame: world}
    west:  {point: [-0.0328894985199726, 0, 0.07303000053864997], frame: world}
    south: {direction: [0, -0.9397, -0.3420], frame: world}
