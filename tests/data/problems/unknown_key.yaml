# Bad input for the CLI exit-code test: 'grasps' is not a key of start.
name: bad
hand: ../../../configs/hands/four_finger_hand.yaml
object: {shape: sphere, radius: 0.035}
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasps: {east: {direction: [1, 0, 0]}}
goal:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp: {east: {direction: [1, 0, 0]}}
