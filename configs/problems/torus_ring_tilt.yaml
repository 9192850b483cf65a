# Issue K's second non-star-shaped mesh: a torus ring, tube radius 1.2 cm about a 3 cm circle
# (8.4 cm across), 4,096 triangles (`scripts/make_mesh.py torus configs/meshes/torus_ring.off`),
# turned by pi/2 about a horizontal axis (the world x axis): from tilted 45 deg one way to 45
# deg the other, through lying flat. Standing on edge (its axis horizontal) the ring has no
# valid grasp for this hand: `dexplan generate` finds none in 3000 candidates, with the axis
# along x or y, so a quarter turn that starts lying flat has no valid goal.
# Contacts are object-frame points (the ring is not star-shaped). The pose and grasps were
# drawn by
#   dexplan generate --mesh configs/meshes/torus_ring.off --start-turn 1,0,0,-45 --turn 1,0,0,90 --seed 1 --out DIR
# (start and goal pass every validity check and in each some finger can let go); the numbers
# below are its output unchanged.
name: torus_ring_tilt
description: Tilt a torus ring (radii 3 and 1.2 cm, 4,096 triangles) by pi/2 about a horizontal axis.
hand: ../hands/four_finger_hand.yaml
object: {name: torus_ring, shape: mesh, file: ../meshes/torus_ring.off}
start:
  object_pose: {xyz: [0.0014270925513456306, 0.0031031501120924285, 0.088428914759577606], quat: [0.92387953251128674, -0.38268343236508978, 0, 0]}
  grasp:
    east: [0.038360188724049782, -0.015839798473576666, -0.0032158403477341303]
    north: [-0.012663502825835169, 0.036822448900101487, 0.0078786623835845372]
    west: [-0.037693478670323952, 0.01665560246707341, 0.0040686541010349344]
    south: [-0.0036155160572910257, -0.02969827790065132, -0.011994426708822477]
goal:
  object_pose: {xyz: [0.0014270925513456306, 0.0031031501120924285, 0.088428914759577606], quat: [0.92387953251128674, 0.38268343236508984, 0, 0]}
  grasp:
    east: [0.037377911919800604, 0.013127404993880315, -0.0070499629507701708]
    north: [-0.0077136565143280994, 0.030490578471680851, -0.011853345356442389]
    west: [-0.036700625945937142, -0.016822267898901372, 0.0058427827736729507]
    south: [0.0033918198328612916, -0.040009278191922695, 0.0062959014737246268]
