# dexplan test hand: coupled_finger.urdf in the native format (the same kinematics).
name: coupled_finger
palm:
  box: {center: [0, 0, -0.01], size: [0.1, 0.1, 0.02]}
fingers:
  - name: f
    base: {xyz: [0.03, 0, 0]}
    joints:
      - {name: abduction, axis: [1, 0, 0], limits: [-0.5, 0.5]}
      - name: proximal
        origin: {xyz: [0, 0, 0.01]}
        axis: [0, 1, 0]
        limits: [-0.5, 1.5]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.04], radius: 0.008}
      - name: middle
        origin: {xyz: [0, 0, 0.04]}
        axis: [0, 1, 0]
        limits: [0, 1.5]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.025], radius: 0.007}
      - name: distal
        origin: {xyz: [0, 0, 0.025]}
        axis: [0, 1, 0]
        limits: [0, 1.1]
        mimic: {joint: middle, multiplier: 0.8, offset: 0.1}
    tip: {point: [0, 0, 0.016], radius: 0.006, length: 0.006}
