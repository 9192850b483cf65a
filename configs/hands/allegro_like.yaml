# An Allegro-Hand-V4-like hand (issue H), written from the hand's published specifications
# (Allegro Hand V4 data sheet dimensions, as quoted in issue H), not from a vendor model file:
# three 4-joint fingers in a row (index, middle, ring) and a 4-joint thumb, each ending in a
# 12 mm fingertip sphere. configs/hands/allegro_like.urdf with allegro_like_urdf.yaml is the
# same hand in the URDF-reference format (tests/core/hand_loader_test.cc checks they agree).
#
# Published figures used (mm, rad):
#   finger bases at y = +43.5 (index), 0 (middle), -43.5 (ring) on the top of the palm, the
#   outer two tilted by +-5 deg; palm height 95;
#   finger: base (abduction joint) to first flexion joint 16.4, proximal 54.0, middle 38.4,
#   distal 38.7 including the fingertip, fingertip radius 12;
#   finger joint ranges: [-0.57, 0.57], [-0.296, 1.71], [-0.274, 1.809], [-0.327, 1.718];
#   thumb base at (-18.2, 19.3, -46.0); thumb links 17.7, 51.4, 54.3 (the last including the
#   fingertip); thumb ranges: [0.363, 1.496], [-0.205, 1.263], [-0.289, 1.744], [-0.262, 1.819].
# Everything else is our choice, marked "(ours)" below: the palm's thickness and width, the
# link radii, the thumb's joint axes and the zero of its first joint, the thumb's first
# offset (not published), and the mounting.
#
# Frames. H (palm frame, the hand's own frame): the fingers extend along +z_H from the top
# of the palm (the palm spans z_H from -0.095 to 0), their row is along y_H, the palm face
# (the side the fingers curl to, where the thumb sits) is -x_H. H's origin is the middle
# finger's base. Joint frames follow the URDF convention (hand-format.md); every link is
# built along its own +z. The tip point is the CENTRE of the fingertip sphere: 38.7 - 12 =
# 26.7 mm beyond the last finger joint (thumb: 54.3 - 12 = 42.3 mm).
#
# Mounting (ours): palm up, as the seed hand is. X_WH turns H by 90 deg about y (hand z ->
# world +x, hand -x -> world +z, hand y -> world y) and lowers it by 12 mm, so that the palm
# face is the world plane z = 0, the fingers lie along world +x from x = 0 (the top of the
# palm) and the palm covers world x in [-0.095, 0]; the thumb's base is 6.2 mm above the
# palm face at world (-0.046, 0.0193, 0.0062).
# Units: metres, radians (limits as published); angles of fixed poses in degrees.
name: allegro_like
palm:
  pose: {xyz: [0, 0, -0.012], rpy_deg: [0, 90, 0]}   # palm up, palm face at world z = 0
  box:
    # 95 mm tall (published); 30 mm thick and 110 mm wide (ours: the finger row is 87 mm
    # between the outer bases, plus the links' radius and a little). Its face x_H = -0.012
    # is in front of the knuckle capsules (radius 9.5 mm about x_H = 0).
    center: [0.003, 0, -0.0475]
    size: [0.03, 0.11, 0.095]
fingers:
  - name: index
    # Published: y = +43.5 mm, tilted 5 deg outwards (its z leans towards +y_H).
    base: {xyz: [0, 0.0435, 0], rpy_deg: [-5, 0, 0]}
    joints: &finger_joints
      - name: abduction                     # about the palm normal (x_B = x_H)
        axis: [1, 0, 0]
        limits: [-0.57, 0.57]               # published
        # Link radii (ours): 9.5 mm, i.e. 19 mm wide links, less than the 12 mm fingertip.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0164], radius: 0.0095}   # 16.4 mm knuckle
      - name: proximal                      # flexion, curling towards the palm face (-x_H)
        origin: {xyz: [0, 0, 0.0164]}       # published: base to first joint 16.4 mm
        axis: [0, -1, 0]                    # positive q turns z_B towards -x_B
        limits: [-0.296, 1.71]              # published
        capsule: {from: [0, 0, 0], to: [0, 0, 0.054], radius: 0.0095}    # proximal 54.0 mm
      - name: middle
        origin: {xyz: [0, 0, 0.054]}        # published: proximal 54.0 mm
        axis: [0, -1, 0]
        limits: [-0.274, 1.809]             # published
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0384], radius: 0.0095}   # middle 38.4 mm
      - name: distal
        origin: {xyz: [0, 0, 0.0384]}       # published: middle 38.4 mm
        axis: [0, -1, 0]
        limits: [-0.327, 1.718]             # published
        # To the fingertip sphere's centre; the sphere (radius 12 mm) is added by the loader.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0267], radius: 0.0095}
    tip: &finger_tip
      point: [0, 0, 0.0267]                 # sphere centre: 38.7 - 12 mm (published)
      radius: 0.012                         # published fingertip radius
      length: 0.012                         # about the radius (hand-format.md, round tips)
  - name: middle
    base: {xyz: [0, 0, 0]}                  # published: y = 0, not tilted
    joints: *finger_joints
    tip: *finger_tip
  - name: ring
    base: {xyz: [0, -0.0435, 0], rpy_deg: [5, 0, 0]}   # published: y = -43.5 mm, 5 deg out
    joints: *finger_joints
    tip: *finger_tip
  - name: thumb
    # Base position published: (-18.2, 19.3, -46.0) mm, on the palm face side, halfway down.
    # Orientation (ours): z_B points out of the palm face, tilted 30 deg back towards the
    # wrist (-z_H), so that the bent thumb reaches across to the fingertips; x_B points
    # towards the fingers (the thumb's flexion side), y_B = y_H.
    base: {xyz: [-0.0182, 0.0193, -0.046], rpy_deg: [0, -120, 0]}
    joints:
      - name: rotation                      # opposition: about the thumb's own axis z_B
        # Zero (ours): at mid range (0.93 rad) the flexion side faces the fingers, turned
        # 20 deg towards the palm's centre line; over the published range it turns from
        # 12 deg outwards (0.363) to 53 deg inwards (1.496).
        origin: {rpy_deg: [0, 0, 33]}
        axis: [0, 0, -1]                    # positive q turns the flexion side towards -y_H
        limits: [0.363, 1.496]              # published
        # 10 mm offset to the abduction joint (ours, not published): the base bracket, which
        # lifts the abduction joint 14.9 mm above the palm face.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.01], radius: 0.0095}
      - name: abduction                     # sideways, positive towards the palm's centre
        origin: {xyz: [0, 0, 0.01]}
        axis: [1, 0, 0]                     # positive q turns z towards -y of this frame
        limits: [-0.205, 1.263]             # published
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0177], radius: 0.0095}   # 17.7 mm link
      - name: proximal                      # flexion towards the fingers (+x of the frame)
        origin: {xyz: [0, 0, 0.0177]}       # published: 17.7 mm
        axis: [0, 1, 0]
        limits: [-0.289, 1.744]             # published
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0514], radius: 0.0095}   # 51.4 mm link
      - name: distal
        origin: {xyz: [0, 0, 0.0514]}       # published: 51.4 mm
        axis: [0, 1, 0]
        limits: [-0.262, 1.819]             # published
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0423], radius: 0.0095}   # to the sphere centre
    tip:
      point: [0, 0, 0.0423]                 # sphere centre: 54.3 - 12 mm (published)
      radius: 0.012                         # same fingertip as the fingers (published)
      length: 0.012
