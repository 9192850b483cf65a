# The Allegro-like hand (configs/hands/allegro_like.yaml, issue H) turning a cube by pi/2
# about the vertical axis. Issue H asked for a 6 cm cube; that task is impossible for this
# hand under the method's model, so this is the nearest possible one: a 6.5 cm cube.
#
# Why not 6 cm. A turn about the vertical moves every face contact round the cube, so every
# finger, the thumb too, must let go at some point, with the other three holding the cube in
# force closure. Without the thumb, the fingers need contacts on opposite faces, and the only
# pair they reach is across y (index on the +y face, ring on the -y face). On a 6 cm cube
# the index's fingertip centre is then at y = 0.03 + 0.012 = 0.042, inside its knuckle at
# y = 0.0435: the finger plane turns inwards, and the curled distal link points outwards,
# away from the face. `dexplan inspect --check` on this file with size 0.06 (or 0.062), the
# same contacts and any of the poses tried ((0.04, 0, 0.06), (0.04, 0, 0.065),
# (0.045, 0, 0.055)): "approach: index reaches its contact from inside the object" and the
# same for the ring; our random-restart IK over the index's 4 joints, at 5 x 5 points of the
# face 4 cm across, found none within the 90 deg approach limit (best 90.8 deg, collisions
# ignored). With the thumb on the -x face, the +x face and the
# top face alone do not hold the cube (mu = 0.8: no force of theirs pulls it towards +x and
# +z at once). Keeping the thumb on its point instead fails at the goal: with the cube turned
# by +-pi/2 about its centre that point faces +-y, and `inspect --check` of that goal says
# "ik: thumb cannot reach its contact (closest 26.1 mm)" (+pi/2) and "(closest 13.1 mm)"
# (-pi/2), the grasp not force closure (d* = -0.0091) in both.
# From 6.5 cm the fingertip centres lie outside the knuckles (y = 0.0445) and the start below
# passes: force closure d* = 0.0313, every finger can let go (d* without each: 0.0294).
#
# How the grasp was chosen: the cube's centre 4 cm beyond the top of the palm and 6 cm above
# it (as the ball's); each fingertip presses the middle of the face towards which it curls
# (middle +x, index +y, ring -y, thumb -x), 1 cm below the centre.
# Goal: the cube turned by pi/2 about z with the fingertips on the same world points; in the
# object frame each finger is on the next face round, so every finger relocates.
name: allegro_cube_vertical
description: The Allegro-like hand turns a 6.5 cm cube by pi/2 about the vertical axis (6 cm is impossible, see the comments).
hand: ../hands/allegro_like.yaml
object:
  shape: box
  size: [0.065, 0.065, 0.065]
start:
  object_pose: {xyz: [0.04, 0, 0.06]}
  grasp:                 # object frame (= world axes at the start)
    index:  [0, 0.0325, -0.01]
    middle: [0.0325, 0, -0.01]
    ring:   [0, -0.0325, -0.01]
    thumb:  [-0.0325, 0, -0.01]
goal:
  object_pose: {xyz: [0.04, 0, 0.06], rpy_deg: [0, 0, 90]}
  grasp:                 # the start's world points
    index:  {point: [0.04, 0.0325, 0.05], frame: world}
    middle: {point: [0.0725, 0, 0.05], frame: world}
    ring:   {point: [0.04, -0.0325, 0.05], frame: world}
    thumb:  {point: [0.0075, 0, 0.05], frame: world}
