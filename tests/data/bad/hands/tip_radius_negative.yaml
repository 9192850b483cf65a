# Bad input (a negative fingertip radius); tests/errors/cases.yaml.
name: dexplan_four_finger
palm:
  pose: {xyz: [0, 0, 0]}                  # palm frame H in the world
  box:
    center: [0, 0, -0.01]                 # 2 cm thick slab, top face at z = 0
    size: [0.14, 0.14, 0.02]              # 14 cm x 14 cm palm
fingers:
  - name: east                            # base at +x, bends towards -x
    base: {xyz: [0.05, 0, 0], rpy_deg: [0, 0, 180]}
    joints: &finger_joints
      - name: abduction                   # sideways swing about the inward (x_B) axis
        axis: [1, 0, 0]
        limits_deg: [-30, 30]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.015], radius: 0.009}   # 1.5 cm knuckle
      - name: proximal                    # flexion towards the palm centre (+x_B)
        origin: {xyz: [0, 0, 0.015]}      # on top of the knuckle
        axis: [0, 1, 0]
        # Leaning back to -45 deg lets a fingertip lift off outwards from contacts close
        # above its own base (regrasps start with a lift along the surface normal).
        limits_deg: [-45, 90]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.05], radius: 0.009}    # 5 cm proximal link
      - name: distal
        origin: {xyz: [0, 0, 0.05]}       # at the end of the proximal link
        axis: [0, 1, 0]
        # 135 deg (a human PIP + DIP together reach about 180 deg) shrinks the unreachable
        # core around the proximal joint to a 3.6 cm radius.
        limits_deg: [0, 135]
        # 4 cm distal link; the capsule's round end reaches exactly the fingertip point
        capsule: {from: [0, 0, 0], to: [0, 0, 0.032], radius: 0.008}
    tip:
      point: [0, 0, 0.04]                 # sharp fingertip at the end of the distal link
      length: 0.015
      radius: -0.008
  - name: north                           # base at +y, bends towards -y
    base: {xyz: [0, 0.05, 0], rpy_deg: [0, 0, -90]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
  - name: west                            # base at -x, bends towards +x
    base: {xyz: [-0.05, 0, 0], rpy_deg: [0, 0, 0]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
  - name: south                           # base at -y, bends towards +y
    base: {xyz: [0, -0.05, 0], rpy_deg: [0, 0, 90]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
