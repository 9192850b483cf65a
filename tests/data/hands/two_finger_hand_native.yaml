# dexplan test hand, native format: the hand of two_finger_hand.urdf / two_finger_hand.yaml
# written out by hand, with the URDF's fixed joints folded in (base = mount shift * mount
# turn; distal origin = spacer * distal origin; tip point = tip joint * tip offset).
# Capsules in the URDF's order.
name: two_finger_test
palm:
  pose: {xyz: [0, 0, 0.1]}
  box: {center: [0, 0, -0.01], size: [0.1, 0.08, 0.02]}
fingers:
  - name: a
    base: {xyz: [0.03, 0, 0], rpy: [0, 0, 3.141592653589793]}
    joints:
      - name: a_abduction
        axis: [1, 0, 0]
        limits: [-0.5, 0.5]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.01], radius: 0.008}
      - name: a_proximal
        origin: {xyz: [0, 0, 0.01]}
        axis: [0, 1, 0]
        limits: [-0.5, 1.5]
        capsule:
          - {from: [0, 0, 0], to: [0, 0, 0.04], radius: 0.008}
          - {from: [0, 0, 0.04], to: [0, 0, 0.04], radius: 0.007}   # the spacer's sphere
      - name: a_distal
        origin: {xyz: [0, 0, 0.042], rpy: [0, 0, 1.5707963267948966]}
        axis: [1, 0, 0]
        limits: [-3.141592653589793, 3.141592653589793]           # continuous
        capsule:
          - {from: [0, 0, 0], to: [0, 0, 0.03], radius: 0.006}
          - {from: [0, 0, 0.03], to: [0, 0, 0.03], radius: 0.006}  # the tip link's sphere
    tip: {point: [0, 0, 0.03]}
  - name: b
    base: {xyz: [-0.03, 0, 0]}
    joints:
      - name: b_j1
        axis: [0, 1, 0]
        limits: [-0.5, 1.5]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.05], radius: 0.007}
      - name: b_j2
        origin: {xyz: [0, 0, 0.05]}
        axis: [0, 1, 0]
        limits: [0, 1.8]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.03], radius: 0.006}
    tip: {point: [0, 0, 0.02], length: 0.01}
