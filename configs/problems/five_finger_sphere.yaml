# The sphere reorientation task (sphere_reorientation.yaml: the same 7 cm ball, start pose
# and goal pose, a rotation by pi about the world x axis) with the five-finger hand, every
# finger grasping (issue #6: the planner works for any number of fingers).
#
# How the grasps were chosen: as in sphere_reorientation.yaml. Each fingertip touches the
# sphere 20 degrees below its equator on the side facing its own base, i.e. in the direction
# (cos 20 cos a, cos 20 sin a, -sin 20) from the centre for a finger at azimuth a = 0, 72,
# 144, 216, 288 deg. Every finger then reaches its contact the way the four-finger hand does:
# abduction 0, proximal -24.5 deg, distal 96.2 deg (limits [-45, 90], [0, 135]), its distal
# link 2-4 deg off the inward surface normal (well inside the friction cone, mu = 0.8,
# half-angle 38.7 deg). Clearances at the start and the goal: 15 mm between the
# sphere and each finger's links outside the 1.5 cm tip stretch, 6 mm between the proximal
# links and the palm, 3.1 cm between the links of neighbouring fingers (4.1 cm with four
# fingers). The planner's validity check (IK, limits, approach, force closure, collision)
# accepts start and goal. Force closure, `dexplan quality --object <this file> --contacts`
# with the object-frame points `dexplan inspect` prints (mesh normals, point contacts with
# friction, mu = 0.8, 8 cone edges, rho = radius): start and goal both eps_L1 = 0.219,
# d* = 0.0127 (the four-finger grasp measured the same way: eps_L1 = 0.231). eps_Linf is not
# computed for 5 x 8 edges (above QualityOptions::max_minkowski_points). Every 4 of the 5
# start contacts are force closure too (eps_L1 0.162 to 0.186): any finger can relocate
# first.
# The goal pose is the start pose turned by pi about x, with the fingertips on the same world
# points: in the object frame, (x, y, z) -> (x, -y, -z), 20 degrees ABOVE the equator on the
# other half of the sphere, so every finger has to relocate at least once. Contacts are given
# as directions from the centre (the radial parameterisation), which puts them exactly on
# the mesh.
name: five_finger_sphere
description: Rotate a 7 cm ball by pi about a horizontal axis with the five-finger hand.
hand: ../hands/five_finger_hand.yaml
object:
  shape: sphere
  radius: 0.035          # 7 cm ball
  subdivisions: 3        # 1280 triangles; largest chord error 0.1 mm
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp:
    f0: {direction: [0.9397, 0, -0.3420]}
    f1: {direction: [0.2904, 0.8937, -0.3420]}
    f2: {direction: [-0.7602, 0.5523, -0.3420]}
    f3: {direction: [-0.7602, -0.5523, -0.3420]}
    f4: {direction: [0.2904, -0.8937, -0.3420]}
goal:
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}
  grasp:
    f0: {direction: [0.9397, 0, 0.3420]}
    f1: {direction: [0.2904, -0.8937, 0.3420]}
    f2: {direction: [-0.7602, -0.5523, 0.3420]}
    f3: {direction: [-0.7602, 0.5523, 0.3420]}
    f4: {direction: [0.2904, 0.8937, 0.3420]}
