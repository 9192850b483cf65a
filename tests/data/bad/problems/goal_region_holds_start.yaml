# Bad input (a goal region that holds the start pose, no goal grasp); tests/errors/cases.yaml.
name: bad
hand: ../../../../configs/hands/four_finger_hand.yaml
object:
  shape: sphere
  radius: 0.035
  subdivisions: 3
start:
  object_pose: {xyz: [0, 0, 0.085]}
  grasp:
    east:  {direction: [0.9397, 0, -0.3420]}
    north: {direction: [0, 0.9397, -0.3420]}
    west:  {direction: [-0.9397, 0, -0.3420]}
    south: {direction: [0, -0.9397, -0.3420]}
goal:
  object_pose: {xyz: [0, 0, 0.09], rpy_deg: [5, 0, 0]}
  region: {position: 0.01, orientation_deg: 10}
