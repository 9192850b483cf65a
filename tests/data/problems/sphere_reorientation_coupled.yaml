# The seed task sphere_reorientation (configs/problems/sphere_reorientation.yaml) with the coupled-joint test hand (four_finger_coupled.yaml).
# The contacts are the seed's.
# Seed task 1 (Table I): reorient a sphere by pi about a horizontal axis (the world x axis).
#
# How the grasps were chosen. The four fingertips touch the sphere 20 degrees below its
# equator, one on each side, facing their finger bases. With the sphere's centre 8.5 cm
# above the palm, each finger reaches its contact with the proximal joint at about -25 deg
# and the distal joint at about 96 deg (inside the limits [-45, 90] and [0, 135]), and the
# distal link points along the inward surface normal (about 3 deg off it), well inside the
# friction cone (mu = 0.8, half-angle 38.7 deg). The links keep 7 mm from the sphere outside
# the last 1.5 cm of the distal link, and 4 cm from each other. Four contacts spread around
# the sphere, below the centre, are force closure with mu = 0.8: the Ferrari-Canny eps_L1
# of both grasps (8 cone edges, rho = radius) is 0.222 with the 1280-face mesh's face normals
# at these points (0.232 with exact sphere normals), computed with qhull.
# The goal pose is the start pose turned by pi about x, with the fingertips on the same world
# points: in the object frame those are 20 degrees ABOVE the equator, on the other half of
# the sphere, so the plan needs finger gaiting. Contacts are given as directions from the
# centre (the radial parameterisation), which puts them exactly on the mesh.
name: sphere_reorientation_coupled
description: Rotate a 7 cm ball by pi about a horizontal axis (seed paper, Table I).
hand: ../hands/four_finger_coupled.yaml
object:
  shape: sphere
  radius: 0.035          # 7 cm ball
  subdivisions: 3        # 1280 triangles; largest chord error 0.1 mm
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp:
    east:  {direction: [0.9397, 0, -0.3420]}     # cos, sin of -20 deg
    north: {direction: [0, 0.9397, -0.3420]}
    west:  {direction: [-0.9397, 0, -0.3420]}
    south: {direction: [0, -0.9397, -0.3420]}
goal:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}
  grasp:                 # the same world points as at the start
    east:  {direction: [0.9397, 0, 0.3420]}
    north: {direction: [0, -0.9397, 0.3420]}
    west:  {direction: [-0.9397, 0, 0.3420]}
    south: {direction: [0, 0.9397, 0.3420]}
