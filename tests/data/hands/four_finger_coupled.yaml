# dexplan test hand: the round-tipped seed hand (four_finger_round_tips.yaml) with each
# finger's distal link split in two, like a human finger's (and the Shadow hand's) middle and
# distal phalanges: a middle joint (0-90 deg) and a distal joint coupled to it 1:1
# (`mimic`), so the two together bend 0-180 deg as the seed's distal joint bends 0-135 deg.
# Middle link 2 cm, distal link 2 cm to the fingertip surface: the 8 mm fingertip sphere is
# centred 1.2 cm past the distal joint. Each finger has 4 joints and a 3-coordinate joint
# vector (abduction, proximal, middle).
name: dexplan_four_finger_coupled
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
      - name: middle
        origin: {xyz: [0, 0, 0.05]}       # at the end of the proximal link
        axis: [0, 1, 0]
        limits_deg: [0, 90]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.02], radius: 0.008}    # 2 cm middle link
      - name: distal
        origin: {xyz: [0, 0, 0.02]}       # at the end of the middle link
        axis: [0, 1, 0]
        limits_deg: [0, 90]
        mimic: {joint: middle, multiplier: 1}   # bends with the middle joint, 1:1
        capsule: {from: [0, 0, 0], to: [0, 0, 0.012], radius: 0.008}   # ends at the tip centre
    tip:
      point: [0, 0, 0.012]                # centre of the fingertip sphere
      radius: 0.008
      length: 0.008
  - name: north                           # base at +y, bends towards -y
    base: {xyz: [0, 0.05, 0], rpy_deg: [0, 0, -90]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.012], radius: 0.008, length: 0.008}
  - name: west                            # base at -x, bends towards +x
    base: {xyz: [-0.05, 0, 0], rpy_deg: [0, 0, 0]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.012], radius: 0.008, length: 0.008}
  - name: south                           # base at -y, bends towards +y
    base: {xyz: [0, -0.05, 0], rpy_deg: [0, 0, 90]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.012], radius: 0.008, length: 0.008}
