# The Allegro-like hand (configs/hands/allegro_like.yaml, issue H) rolling a can (5 cm
# across, 8 cm long) lying on its side by pi/2 about its own axis.
#
# The can lies along the world y axis, across the finger row, its centre 4 cm beyond the top
# of the palm and 6 cm above it (its side 3.5 cm above the palm). The index and the ring
# press its two end caps (the finger bases are 8.7 cm apart, the caps 8 cm), 6 mm
# below the axis; the middle finger and the thumb press its side from +x and -x,
# 20 deg below the axis. `dexplan inspect --check`: start and goal pass, force closure
# d* = 0.0265, and every finger can let go (d* without index, middle, ring, thumb: 0.0247,
# 0.0248, 0.0247, 0.0248): the caps' pinch with either side contact holds the can.
# Goal: rolled by pi/2 about its axis (world y), the fingertips on the same world points
# (contacts in the world frame): in the object frame the caps' contacts turn by a quarter
# turn about the caps' centres and the side contacts move a quarter turn round the can, so
# every finger relocates. The 32-segment side maps onto itself under a quarter turn, so the
# goal grasp is the start's, seen in the world.
name: allegro_can_roll
description: The Allegro-like hand rolls a 5 x 8 cm can lying on its side by pi/2 about its axis.
hand: ../hands/allegro_like.yaml
object:
  shape: cylinder
  radius: 0.025
  height: 0.08
  segments: 32
start:
  object_pose: {xyz: [0.04, 0, 0.06], rpy_deg: [-90, 0, 0]}   # the can's axis (z) along world +y
  grasp:                 # directions from the can's centre, world frame
    index:  {direction: [0, 1, -0.15], frame: world}        # on the +y cap
    middle: {direction: [0.94, 0, -0.342], frame: world}    # on the side, 20 deg below the axis
    ring:   {direction: [0, -1, -0.15], frame: world}       # on the -y cap
    thumb:  {direction: [-0.94, 0, -0.342], frame: world}
goal:
  object_pose: {xyz: [0.04, 0, 0.06], rpy_deg: [-90, 90, 0]}  # the start turned by pi/2 about world y
  grasp:
    index:  {direction: [0, 1, -0.15], frame: world}
    middle: {direction: [0.94, 0, -0.342], frame: world}
    ring:   {direction: [0, -1, -0.15], frame: world}
    thumb:  {direction: [-0.94, 0, -0.342], frame: world}
