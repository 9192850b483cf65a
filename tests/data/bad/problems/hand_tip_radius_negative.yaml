# Bad input (hand: negative fingertip radius); tests/errors/cases.yaml.
name: bad
hand: ../hands/tip_radius_negative.yaml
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
  object_pose: {xyz: [0, 0, 0.085], rpy_deg: [180, 0, 0]}
  grasp:
    east:  {direction: [0.9397, 0, 0.3420]}
    north: {direction: [0, -0.9397, 0.3420]}
    west:  {direction: [-0.9397, 0, 0.3420]}
    south: {direction: [0, 0.9397, 0.3420]}
