# Bad input (no fingers); tests/errors/cases.yaml.
name: dexplan_four_finger
palm:
  pose: {xyz: [0, 0, 0]}                  # palm frame H in the world
  box:
    center: [0, 0, -0.01]                 # 2 cm thick slab, top face at z = 0
    size: [0.14, 0.14, 0.02]              # 14 cm x 14 cm palm
fingers: []
