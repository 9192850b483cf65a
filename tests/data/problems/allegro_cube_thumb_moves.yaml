# A task with no plan under the method's model, for the tests that need a query that runs
# until its limit or a signal ends it (tests/errors/limits_test.cc, signal_test.cc), however
# fast the planner becomes.
#
# The start is that of configs/problems/allegro_cube_horizontal.yaml (the Allegro-like hand
# holding a 6 cm cube). The goal keeps the cube where it is and moves the thumb's contact
# 1 cm along its face (y), the other three contacts unchanged. The thumb can never let go
# of this cube: no three of the other fingertips hold it in force closure anywhere (the
# index and ring cannot reach the +-y faces from outside, and contacts on the +x and top
# faces alone cannot pull the cube towards +x and +z at once; allegro_cube_horizontal.yaml
# gives the numbers). A transfer keeps every contact where it is on the object, so the
# thumb's contact never moves and no plan reaches the goal. `dexplan inspect --check`
# passes both the start and the goal: force closure d* = 0.0167 and 0.015; index, middle
# and ring can let go, the thumb cannot. The planner's up-front checks (some finger can let
# go at the start and at the goal) therefore pass, and the query searches until it stops.
name: allegro_cube_thumb_moves
description: The Allegro-like hand would move its thumb's contact on a 6 cm cube, which it cannot let go of (no plan exists).
hand: ../../../configs/hands/allegro_like.yaml
object:
  shape: box
  size: [0.06, 0.06, 0.06]
start:
  object_pose: {xyz: [0.04, 0, 0.06]}
  grasp:                 # object frame (= world axes)
    index:  [0.03, 0.022, -0.018]
    middle: [0.03, 0, 0]
    ring:   [0.03, -0.022, -0.018]
    thumb:  [-0.03, 0, 0]
goal:
  object_pose: {xyz: [0.04, 0, 0.06]}
  grasp:
    index:  [0.03, 0.022, -0.018]
    middle: [0.03, 0, 0]
    ring:   [0.03, -0.022, -0.018]
    thumb:  [-0.03, 0.01, 0]
