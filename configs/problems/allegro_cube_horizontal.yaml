# The Allegro-like hand (configs/hands/allegro_like.yaml, issue H) turning a 6 cm cube by
# pi/2 about a horizontal axis (the world x axis, the line from the thumb to the middle
# finger): the cube turns between the thumb and the middle finger.
#
# The thumb cannot let go of this cube anywhere. Without the thumb the fingers would need
# contacts on opposite faces; across y (the index on the +y face, the ring on the -y face)
# their distal links cannot reach those faces from outside: the index's base is at
# y = 0.0435 and its fingertip centre would be at y = 0.042, so its finger plane runs along
# the face (`inspect --check` with the index at [0.005, 0.03, -0.01]: "approach: index
# reaches its contact from inside the object"; our random-restart IK over its 4 joints, at
# 5 x 5 points of the face 4 cm across, found at best 90.8 deg between the distal link and
# the inward normal, above the 90 deg limit, even with collisions ignored). On the
# +x face and the top face alone three contacts are not force closure (with mu = 0.8 no
# force of theirs can pull the cube towards +x and +z at once). So the thumb's contact stays
# on the same point of the cube for the whole plan: the centre of the -x face, on the
# rotation axis, where a turn about x leaves it in place.
# How the grasp was chosen: the cube's centre 4 cm beyond the top of the palm and 6 cm above
# it (as the ball's); thumb and middle pinch the centres of the -x and +x faces (the
# rotation axis), index and ring press the +x face below its centre, 2.2 cm to either side
# (their fingertip spheres keep clear of the middle's). `dexplan inspect --check`: start and
# goal pass, force closure d* = 0.0167, index, middle and ring can let go (d* without each:
# 0.0239, 0.0195, 0.0239), the thumb not.
# Goal: the cube turned by pi/2 about x; thumb and middle on the same face centres, index
# and ring on the same world points as at the start (in the object frame their contacts
# turn by -pi/2 about the face's centre), so index and ring relocate.
name: allegro_cube_horizontal
description: The Allegro-like hand turns a 6 cm cube by pi/2 about a horizontal axis.
hand: ../hands/allegro_like.yaml
object:
  shape: box
  size: [0.06, 0.06, 0.06]
start:
  object_pose: {xyz: [0.04, 0, 0.06]}
  grasp:                 # object frame (= world axes at the start)
    index:  [0.03, 0.022, -0.018]
    middle: [0.03, 0, 0]
    ring:   [0.03, -0.022, -0.018]
    thumb:  [-0.03, 0, 0]
goal:
  object_pose: {xyz: [0.04, 0, 0.06], rpy_deg: [90, 0, 0]}
  grasp:
    index:  {point: [0.07, 0.022, 0.042], frame: world}    # the start's world points
    middle: [0.03, 0, 0]                                   # the same face centres
    ring:   {point: [0.07, -0.022, 0.042], frame: world}
    thumb:  [-0.03, 0, 0]
