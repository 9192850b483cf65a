# Issue K's first non-star-shaped mesh: an L-shaped block, 6 x 4 x 3 cm with a 3 x 2 cm notch
# out of one corner, 5,120 triangles (`scripts/make_mesh.py l-block configs/meshes/l_block.off`:
# the 20-triangle block cut four times at its edge midpoints, so the shape is the 20-triangle
# one), upright, turned by pi/2 about the vertical axis. The radial parameterisation does not
# apply (the block is not star-shaped about its centroid), so contacts are object-frame points.
# The pose and grasps were drawn by
#   dexplan generate --mesh configs/meshes/l_block.off --start-turn 0,0,1,0 --turn 0,0,1,90 --seed 1 --out DIR
# which keeps only start and goal configurations that pass every validity check and in which
# some finger can let go; the numbers below are its output unchanged. The goal pose is the
# start turned by pi/2 about the world z axis through the block's centroid.
name: l_block_quarter_turn
description: Turn a 6 x 4 x 3 cm L-shaped block (5,120 triangles) by pi/2 about the vertical axis.
hand: ../hands/four_finger_hand.yaml
object: {name: l_block, shape: mesh, file: ../meshes/l_block.off}
start:
  object_pose: {xyz: [0.0089049588741899263, 0.0072603189653910796, 0.085324652433825518], quat: [1, 0, 0, 0]}
  grasp:
    east: [0.030000000000000002, -0.016392908172082266, -0.013283859791969986]
    north: [-0.0063025714772606857, 0.020000000000000004, 0.0095095326264835172]
    west: [-0.029999999999999999, 0.0071338025337351211, 0.011404168404098039]
    south: [0.016308195896458863, -0.02, -0.011081345740843533]
goal:
  object_pose: {xyz: [0.00057162554085629777, 0.0089269856320580571, 0.085324652433825518], quat: [0.70710678118654757, 0, 0, 0.70710678118654746]}
  grasp:
    east: [0.0040824563956820938, -0.02, 0.0092563716377698658]
    north: [0.029999999999999999, -0.00078362689251482327, -0.0062791810481802844]
    west: [-0.0077489929325466281, 0.020000000000000004, -0.0073154835323844579]
    south: [-0.029999999999999999, -0.014775530942845932, -0.0037094743352875125]
