# dexplan test hand: the seed hand (configs/hands/four_finger_hand.yaml) with round fingertips.
# Each distal capsule (radius 8 mm, to 3.2 cm) ends in an 8 mm fingertip sphere centred at
# its end, so the fingertip surface is where the sharp hand's tip point was (4 cm); the
# last 8 mm of the link before the sphere's centre may touch the object (tip length).
#
# The seed hand: four identical 3-joint fingers (abduction + two flexions) standing
# on a square palm, one finger on each side, all bending towards the palm centre so that the
# fingertip workspaces overlap in the region 6-10 cm above the palm centre where objects are
# held. Human scale: proximal link 5 cm, distal link 4 cm, link radii 8-9 mm
# (an adult index finger: proximal phalanx ~4.5 cm, middle + distal ~4.5 cm, ~17 mm thick).
#
# Frames. H (palm frame) = world frame: z up, the palm's top face is the plane z = 0.
# Each finger base frame B sits on the palm top, 5 cm from the centre, with x_B pointing
# horizontally to the palm centre and z_B up. Joint frames follow the URDF convention: a
# joint's `origin` is its frame in the previous link's frame, its child link frame is the
# joint frame rotated by q about `axis`. Every link of a finger is built along its own +z.
# Units: metres; limits in degrees (limits_deg) or radians (limits).
name: dexplan_four_finger_round_tips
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
        # 4 cm distal link: the capsule ends at the centre of the 8 mm fingertip sphere
        capsule: {from: [0, 0, 0], to: [0, 0, 0.032], radius: 0.008}
    tip:
      point: [0, 0, 0.032]                # centre of the fingertip sphere
      radius: 0.008
      length: 0.008
  - name: north                           # base at +y, bends towards -y
    base: {xyz: [0, 0.05, 0], rpy_deg: [0, 0, -90]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.032], radius: 0.008, length: 0.008}
  - name: west                            # base at -x, bends towards +x
    base: {xyz: [-0.05, 0, 0], rpy_deg: [0, 0, 0]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.032], radius: 0.008, length: 0.008}
  - name: south                           # base at -y, bends towards +y
    base: {xyz: [0, -0.05, 0], rpy_deg: [0, 0, 90]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.032], radius: 0.008, length: 0.008}
