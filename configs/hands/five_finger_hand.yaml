# dexplan five-finger hand: the four-finger hand (four_finger_hand.yaml) with a fifth finger,
# for planning with more fingers than the seed's (issue #6). Five identical 3-joint fingers
# (abduction + two flexions), each exactly a four-finger hand finger (same link lengths,
# capsules, tip and joint limits), standing on the same palm.
#
# How it was designed. The four-finger hand puts its bases on a circle of radius 5 cm around
# the palm centre, 90 degrees apart, each finger bending towards the centre; its fingertips
# reach an object held ~8.5 cm above the palm centre. Here the five bases sit on the same
# 5 cm circle, spread evenly: finger f<k> at azimuth 72 k degrees from the palm's +x axis
# (f0 is where the four-finger hand's `east` is). A finger's reach relative to the palm
# centre does not depend on its azimuth, so every fingertip reaches the same region above
# the palm centre as in the four-finger hand. Adjacent bases are 2 * 5 * sin(36 deg) =
# 5.9 cm apart (7.1 cm with four fingers); with link radii of 8-9 mm, neighbouring fingers
# touching a 7 cm ball 20 degrees below its equator keep 3.1 cm between their links
# (configs/problems/five_finger_sphere.yaml). The 14 cm x 14 cm palm is kept: every base is
# inside it.
#
# Frames, as in the four-finger hand. H (palm frame) = world frame: z up, the palm's top face
# is the plane z = 0. Finger f<k>'s base frame B sits on the palm top at
# 5 cm * (cos 72k, sin 72k, 0) with x_B pointing horizontally to the palm centre (yaw
# 72 k + 180 degrees) and z_B up. Units: metres; limits in degrees.
name: dexplan_five_finger
palm:
  pose: {xyz: [0, 0, 0]}                  # palm frame H in the world
  box:
    center: [0, 0, -0.01]                 # 2 cm thick slab, top face at z = 0
    size: [0.14, 0.14, 0.02]              # 14 cm x 14 cm palm
fingers:
  - name: f0                              # azimuth 0 deg (+x), bends towards -x
    base: {xyz: [0.05, 0, 0], rpy_deg: [0, 0, 180]}
    joints: &finger_joints                # the four-finger hand's finger
      - name: abduction                   # sideways swing about the inward (x_B) axis
        axis: [1, 0, 0]
        limits_deg: [-30, 30]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.015], radius: 0.009}   # 1.5 cm knuckle
      - name: proximal                    # flexion towards the palm centre (+x_B)
        origin: {xyz: [0, 0, 0.015]}      # on top of the knuckle
        axis: [0, 1, 0]
        limits_deg: [-45, 90]
        capsule: {from: [0, 0, 0], to: [0, 0, 0.05], radius: 0.009}    # 5 cm proximal link
      - name: distal
        origin: {xyz: [0, 0, 0.05]}       # at the end of the proximal link
        axis: [0, 1, 0]
        limits_deg: [0, 135]
        # 4 cm distal link; the capsule's round end reaches exactly the fingertip point
        capsule: {from: [0, 0, 0], to: [0, 0, 0.032], radius: 0.008}
    tip:
      point: [0, 0, 0.04]                 # sharp fingertip at the end of the distal link
      length: 0.015                       # last 1.5 cm of the distal link may touch the object
  - name: f1                              # azimuth 72 deg
    base: {xyz: [0.0154508, 0.0475528, 0], rpy_deg: [0, 0, -108]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
  - name: f2                              # azimuth 144 deg
    base: {xyz: [-0.0404508, 0.0293893, 0], rpy_deg: [0, 0, -36]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
  - name: f3                              # azimuth 216 deg
    base: {xyz: [-0.0404508, -0.0293893, 0], rpy_deg: [0, 0, 36]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
  - name: f4                              # azimuth 288 deg
    base: {xyz: [0.0154508, -0.0475528, 0], rpy_deg: [0, 0, 108]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.04], length: 0.015}
