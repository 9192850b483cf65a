# Issue K's first non-star-shaped mesh: an L-shaped block, 6 x 4 x 3 cm with a 4 x 2 cm notch
# out of one corner (two arms 2 cm wide), 5,120 triangles (`scripts/make_mesh.py l-block
# configs/meshes/l_block.off`: the 20-triangle block cut four times at its edge midpoints, so
# the shape is the 20-triangle one), upright, turned by pi/2 about the vertical axis. It is
# not star-shaped about its centroid (`dexplan inspect`: margin -5 mm), so contact paths are
# heat-method geodesics and contacts are object-frame points. The pose and grasps were drawn
# by
#   dexplan generate --mesh configs/meshes/l_block.off --start-turn 0,0,1,0 --turn 0,0,1,90 --seed 1 --out DIR
# which keeps only start and goal configurations that pass every validity check and in which
# some finger can let go; the numbers below are its output unchanged. The goal pose is the
# start turned by pi/2 about the world z axis through the block's centroid.
name: l_block_quarter_turn
description: Turn a 6 x 4 x 3 cm L-shaped block (5,120 triangles) by pi/2 about the vertical axis.
hand: ../hands/four_finger_hand.yaml
object: {name: l_block, shape: mesh, file: ../meshes/l_block.off}
start:
  object_pose: {xyz: [0.0098743300347529303, 0.00052301712116837457, 0.082489778241169681], quat: [1, 0, 0, 0]}
  grasp:
    east: [0.030000000000000002, -0.016750374808080708, -0.014691563863028783]
    north: [-0.016476956469688938, 0.02, 0.013491260098315489]
    west: [-0.029999999999999999, 0.00593530124279339, -0.0015562193083189962]
    south: [0.0079326292293626643, -0.02, -0.0023344855193263804]
goal:
  object_pose: {xyz: [-0.00012566996524712368, 0.00052301712116854283, 0.082489778241169681], quat: [0.70710678118654757, 0, 0, 0.70710678118654746]}
  grasp:
    east: [-0.00099738642755978668, -0.02, 0.008391118013677288]
    north: [0.029999999999999999, -0.015172579408999493, 0.01408047167106574]
    west: [-0.0137519924230033, 0.02, 0.010304992687381435]
    south: [-0.029999999999999999, -0.015219598979142676, 0.0052483617719907994]
