# The Allegro-like hand (configs/hands/allegro_like.yaml, issue H) turning a 7 cm ball by pi
# about a horizontal axis (the world x axis, from the thumb's side to the middle finger's).
#
# The hand is mounted palm up: the palm face is the plane z = 0, the fingers lie along +x
# from x = 0 and curl up and back (towards -x); the thumb stands on the palm at
# (-0.046, 0.019, 0.006) and curls towards +x. The ball's centre is 4 cm beyond the top of the
# palm and 6 cm above it (its bottom 2.5 cm above the palm), where the curled fingers and the
# thumb meet (a reachability map of the fingertip-sphere centres over contact directions
# chose it).
# How the grasp was chosen: the four contacts in a cross, seen from above, below the equator
# (contact directions from the centre, world frame): middle at azimuth 0 (towards +x), index
# at 90 (+y), ring at 270 (-y), each 15 deg (index, ring) or 30 deg (middle, thumb) below the
# equator, thumb at 180 (-x). The index and ring pinch the ball across y, the middle and the
# thumb across x. `dexplan inspect --check` on this file: start and goal pass (reach, limits,
# approach, force closure d* = 0.0203, no collision), and every finger can let go, the thumb
# too (d* without index, middle, ring, thumb: 0.0144, 0.022, 0.0125, 0.022).
# Goal: the ball turned by pi about x with the fingertips on the same world points (contacts
# given in the world frame): in the object frame each contact is mirrored to the other half
# of the ball, so every finger has to relocate. The goal grasp is given because the
# planner's random goal-grasp sampling finds none for this hand (without goal.grasp:
# "invalid goal: no valid grasp found at the goal pose in 1000 samples").
name: allegro_ball_horizontal
description: The Allegro-like hand turns a 7 cm ball by pi about a horizontal axis.
hand: ../hands/allegro_like.yaml
object:
  shape: sphere
  radius: 0.035          # 7 cm ball
  subdivisions: 3        # 1280 triangles; largest chord error 0.1 mm
start:
  object_pose: {xyz: [0.04, 0, 0.06]}
  grasp:                 # directions (cos el cos az, cos el sin az, sin el)
    index:  {direction: [0, 0.9659, -0.2588], frame: world}       # az 90, el -15
    middle: {direction: [0.866, 0, -0.5], frame: world}           # az 0, el -30
    ring:   {direction: [0, -0.9659, -0.2588], frame: world}      # az 270, el -15
    thumb:  {direction: [-0.866, 0, -0.5], frame: world}          # az 180, el -30
goal:
  object_pose: {xyz: [0.04, 0, 0.06], rpy_deg: [180, 0, 0]}
  grasp:                 # the same world points as at the start
    index:  {direction: [0, 0.9659, -0.2588], frame: world}
    middle: {direction: [0.866, 0, -0.5], frame: world}
    ring:   {direction: [0, -0.9659, -0.2588], frame: world}
    thumb:  {direction: [-0.866, 0, -0.5], frame: world}
