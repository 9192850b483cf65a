# The Shadow-like hand (configs/hands/shadow_like.yaml, palm up) turning a 7 cm ball by pi
# about a horizontal axis: the world y axis through the ball's centre, the axis that runs
# along the palm from the wrist to the knuckles (issue H).
#
# Why this axis. With the ball over the palm the four fingers reach it only from the
# knuckles' side (+y) and the sides, and press it towards the wrist: alone they hold it in
# force closure only in a few grasps (of 8 random valid grasps tried, 2 let the thumb go),
# so the thumb, which presses it back, usually cannot let go (`inspect --check`: the thumb
# is not among the fingers that can). Its contact then stays where it is on the ball. Turned
# about y, the thumb's contact on the y axis does not move, and the middle and ring fingers'
# contacts, 15 deg off the axis's other end, barely do; the first and little fingers'
# contacts go round the axis and must be regrasped. About the x axis (across the palm) the
# thumb's contact would have to travel half-way round the ball, to the fingers' side.
#
# Where the ball is. Its centre 45 mm towards the knuckles from the palm's centre (over the
# palm, 2.5 mm inside its distal edge) and 55 mm above the palm (20 mm between the ball and
# the palm). Of 26 centres tried (x -1 to 1 cm, y 2 to 6 cm, z 5.5 to 8.5 cm), here the
# planner's way of drawing contacts (within 60 deg of the horizontal direction to each
# finger's base) most often gives contacts that every finger then reaches from outside the
# ball, and even here only about 1 % of the five-finger draws do (per finger, in our
# emulation of the planner's draws, 20 each: thumb 0.95, middle and ring 0.55, first 0.3,
# little 0.15; the first and little fingers' bases lie almost sideways of the ball, while
# they reach it only from the knuckles' side).
#
# How the grasp was chosen. Every contact on the ball's equator (the horizontal plane through
# its centre), at azimuth (from the world x axis, seen from above): first 35 deg, middle
# 75 deg, ring 105 deg, little 145 deg (symmetric about the hand's middle plane x = 0, the
# middle and ring fingers 15 deg either side of the y axis) and the thumb at -90 deg, on the
# y axis. The fingers reach them with J4, J3, J2 = J1 at (10.5, 24.4, 74.7) deg (first;
# little with J4 -10.5), (1.0, 12.9, 62.3) deg (middle; ring with J4 -1.0), each distal link
# 44 deg off the inward normal; the thumb (redundant) reaches it, in one of its solutions,
# with its distal link 15 deg off the normal. Clearances at the start (our kinematics,
# capsules as in the hand file): 3.3 mm between the middle and ring fingers' links, 6.0 mm
# between the first and middle (ring and little), 3.3 mm (middle, ring) and 9.6 mm (first,
# little) between the ball and the links outside the fingertip stretch, 2 mm between the
# links and the palm. Force closure (mesh normals, mu = 0.8, 8 cone edges, the planner's
# 10 % friction margin): d* = 0.0169; each of first, middle, ring and little can let go (d* of
# the other four 0.019, 0.023, 0.023, 0.019), the thumb cannot.
# The goal pose is the start pose turned by pi about y, with the fingertips on the same
# world points (given in the world frame): in the object frame the first and little fingers
# swap their contacts, and so do the middle and ring fingers; the thumb keeps its own (on the
# axis). A goal without a grasp ("any grasp at the goal pose") is not used: with the default
# contact sampler the planner's goal sampler found no valid grasp at the goal pose in its
# 1000 tries (invalid_goal), as contacts facing the finger bases rarely suit all five
# fingers of this hand at once (with `contact_sampling: reachable` it finds some, but
# seed 1 found no plan in 60 s either).
# Contacts are given as directions from the centre (the radial parameterisation), which
# puts them exactly on the mesh; (cos a, sin a, 0) for azimuth a.
# Planning: with the seed paper's node sampler (contact_sampling: facing_bases,
# node_projection: free_pose), and with reachable contacts and the free-pose projection, no
# plan in 60 s for seeds 1-5; with the ball turned by pi/4 instead of pi, the same grasps
# plan in under a second. With today's defaults (reachable contacts, fixed-pose projection)
# 50 of 50 seeds plan in 60 s (the times: docs/BENCHMARKS.md, the first section).
name: shadow_ball_horizontal
description: Turn a 7 cm ball by pi about a horizontal axis (along the palm) with the Shadow-like hand.
hand: ../hands/shadow_like.yaml
object:
  shape: sphere
  radius: 0.035          # 7 cm ball
  subdivisions: 3        # 1280 triangles; largest chord error 0.1 mm
start:
  object_pose: {xyz: [0, 0.045, 0.055]}
  grasp:
    first:  {direction: [0.8192, 0.5736, 0]}      # azimuth 35 deg
    middle: {direction: [0.2588, 0.9659, 0]}      # 75 deg
    ring:   {direction: [-0.2588, 0.9659, 0]}     # 105 deg
    little: {direction: [-0.8192, 0.5736, 0]}     # 145 deg
    thumb:  {direction: [0, -1, 0]}               # -90 deg, on the turning axis
goal:
  object_pose: {xyz: [0, 0.045, 0.055], rpy_deg: [0, 180, 0]}
  grasp:                 # the same world points as at the start
    first:  {direction: [0.8192, 0.5736, 0], frame: world}
    middle: {direction: [0.2588, 0.9659, 0], frame: world}
    ring:   {direction: [-0.2588, 0.9659, 0], frame: world}
    little: {direction: [-0.8192, 0.5736, 0], frame: world}
    thumb:  {direction: [0, -1, 0], frame: world}
