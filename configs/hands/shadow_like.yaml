# dexplan Shadow-like hand: a five-finger hand (first, middle, ring and little finger, and a
# thumb) with the published dimensions and joint ranges of the Shadow Dexterous Hand,
# mounted palm up like the seed's hand (four_finger_hand.yaml): the palm faces world +z and
# the fingers curl upwards, over the palm.
#
# Where the numbers come from. Only the Shadow Dexterous Hand's published dimensions and
# ranges (as quoted in issue H), never its vendor model files (URDF / xacro):
#   fingers (mm)   proximal 45, middle 25, distal 26 (the distal includes the fingertip);
#                  fingertip a sphere of diameter 20; knuckles 22 apart;
#   thumb (mm)     proximal 38, middle 32, distal 27.5;
#   ranges (deg)   J4 -20..20 (abduction), J3 -15..90 (proximal flexion), J2 and J1 0..90,
#                  J1 coupled to J2 (the distal joint follows the middle one 1:1);
#                  thumb TH5 -60..60, TH4 0..70, TH3 -12..12, TH2 -40..40, TH1 -15..90, five
#                  independent joints.
# Every other number is our choice, marked "chosen" below: the published figures give no palm
# size, no joint offsets inside a knuckle, no link widths, no thumb base position or joint
# axis directions, and no thumb fingertip size.
#
# Left out. The little finger's extra metacarpal joint LF5 (it cups the palm) is left out: the
# little finger is a finger like the other three. The wrist (WR1, WR2) is not part of the
# hand: the palm is motionless. Links are capsules, not the real phalanx shapes.
#
# Frames. H (palm frame) = world frame: z up (out of the palm), the palm's top face is the
# plane z = 0, the palm's centre is the origin, y points from the wrist to the knuckles and x
# to the thumb side (a right hand seen palm up, fingers pointing away from the viewer).
# A finger's base frame B sits at its knuckle with z_B = +y_H (along the straight finger),
# y_B = -z_H and x_B = +x_H (rpy [-90, 0, 0]); every link is built along its own +z, and a
# positive flexion (axis +x) turns the finger from pointing along +y_H towards +z_H, out of
# the palm. With all joints at 0 a finger lies straight, parallel to the palm, along +y.
# Units: metres; limits in degrees.
name: shadow_like
palm:
  pose: {xyz: [0, 0, 0]}                  # palm frame H in the world
  box:
    # Chosen: a palm 90 mm wide (the four knuckles span 3 x 22 = 66 mm, plus a finger width
    # of about 12 mm on each side), 95 mm long from the wrist to the knuckle line (an adult
    # palm is 95-105 mm long) and 25 mm thick, top face at z = 0.
    center: [0, 0, -0.0125]
    size: [0.090, 0.095, 0.025]
fingers:
  # Knuckles 22 mm apart (published), centred on the palm: x = +-11 and +-33 mm. Chosen: all
  # four on one straight line 2.5 mm beyond the palm's distal edge (y = 50 mm), 10 mm above
  # the palm's top face, so a straight finger (8 mm capsules) clears the palm by 2 mm.
  - name: first                           # the index finger, next to the thumb
    base: {xyz: [0.033, 0.050, 0.010], rpy_deg: [-90, 0, 0]}
    joints: &finger_joints
      - name: J4                          # abduction, about the palm normal (-y_B = +z_H)
        # Positive turns the finger towards the thumb side (+x).
        axis: [0, 1, 0]
        limits_deg: [-20, 20]             # published
        # No geometry: chosen, J3 sits at J4 (the knuckle is a universal joint).
      - name: J3                          # proximal flexion, towards +z_H (out of the palm)
        axis: [1, 0, 0]
        limits_deg: [-15, 90]             # published
        # 45 mm proximal link (published). Radius 8 mm chosen, a 16 mm finger: the lower end
        # of a plausible 16-20 mm, so that neighbours 22 mm apart keep 6 mm between their
        # links (their 20 mm fingertip spheres keep only 2 mm). Of 60 random grasps of the ball
        # task (configs/problems/shadow_ball_horizontal.yaml) drawn from the contacts each
        # finger reaches, 8 passed every check with 8 mm links, 4 with 9 mm: most of the
        # others had neighbouring fingers in collision.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.045], radius: 0.008}
      - name: J2                          # middle flexion
        origin: {xyz: [0, 0, 0.045]}      # at the end of the proximal link
        axis: [1, 0, 0]
        limits_deg: [0, 90]               # published
        # 25 mm middle link (published); radius 8 mm chosen, as the proximal link's.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.025], radius: 0.008}
      - name: J1                          # distal flexion, coupled to J2 1:1 (published)
        origin: {xyz: [0, 0, 0.025]}      # at the end of the middle link
        axis: [1, 0, 0]
        limits_deg: [0, 90]               # published
        mimic: {joint: J2, multiplier: 1}
        # The 26 mm distal link (published) ends in the 20 mm fingertip sphere: its centre is
        # 26 - 10 = 16 mm beyond J1. Radius 8 mm chosen, under the sphere's 10 mm, so the
        # sphere is the distal link's outermost surface near the tip.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.016], radius: 0.008}
    tip:
      point: [0, 0, 0.016]                # centre of the fingertip sphere, 16 mm beyond J1
      radius: 0.010                       # published: 20 mm diameter
      length: 0.010                       # chosen: about the radius (docs/hand-format.md)
  - name: middle
    base: {xyz: [0.011, 0.050, 0.010], rpy_deg: [-90, 0, 0]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.016], radius: 0.010, length: 0.010}
  - name: ring
    base: {xyz: [-0.011, 0.050, 0.010], rpy_deg: [-90, 0, 0]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.016], radius: 0.010, length: 0.010}
  - name: little                          # LF5 left out (above)
    base: {xyz: [-0.033, 0.050, 0.010], rpy_deg: [-90, 0, 0]}
    joints: *finger_joints
    tip: {point: [0, 0, 0.016], radius: 0.010, length: 0.010}
  # The thumb. Chosen: its base (TH5 and TH4, one universal joint) at the palm's radial corner
  # near the wrist, x = 34 mm, y = -45 mm, 12 mm above the palm's top face (a 10 mm capsule
  # lying flat clears the palm by 2 mm). With both base joints at 0 the thumb lies flat,
  # pointing along a = (-sin 20, cos 20, 0): towards the knuckles, 20 deg in from the palm's
  # radial edge. The base frame: z_B = a, x_B = (cos 20, sin 20, 0), y_B = -z_H (rpy
  # [-90, 0, 20]).
  #   TH5 (about a) turns the thumb about its lying direction, swinging a lifted thumb
  #   across the palm (negative) or away from it (positive);
  #   TH4 (about x_B) lifts it out of the palm's plane, towards +z_H;
  #   TH3 and TH1 (about -x of their frames) bend it back towards the palm, down onto what the
  #   fingers hold; TH2 (about y of its frame) swings the middle and distal links sideways.
  # Chosen: TH3 and TH2 both at the end of the proximal link (the thumb's knuckle); the
  # published figures give no offset between them. At mid range (TH5 0, TH4 35, TH3 0, TH2 0,
  # TH1 37.5 deg) the thumb opposes the fingers at mid range (J4 0, J3 37.5, J2 = J1 45): its
  # fingertip points at theirs (34 deg off the line to the middle finger's fingertip, 59 mm
  # away) and the two distal links point against each other (their directions' dot product
  # is -0.61).
  - name: thumb
    base: {xyz: [0.034, -0.045, 0.012], rpy_deg: [-90, 0, 20]}
    joints:
      - name: TH5                         # rotation about the thumb's lying direction a
        axis: [0, 0, 1]
        limits_deg: [-60, 60]             # published
      - name: TH4                         # lift out of the palm's plane (abduction)
        axis: [1, 0, 0]
        limits_deg: [0, 70]               # published
        # 38 mm proximal link (published); radius 10 mm chosen (a thumb is thicker).
        capsule: {from: [0, 0, 0], to: [0, 0, 0.038], radius: 0.010}
      - name: TH3                         # flexion at the thumb's knuckle
        origin: {xyz: [0, 0, 0.038]}      # at the end of the proximal link
        axis: [-1, 0, 0]
        limits_deg: [-12, 12]             # published
      - name: TH2                         # sideways swing, at the same knuckle (chosen)
        axis: [0, 1, 0]
        limits_deg: [-40, 40]             # published
        # 32 mm middle link (published); radius 9 mm chosen.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.032], radius: 0.009}
      - name: TH1                         # distal flexion
        origin: {xyz: [0, 0, 0.032]}      # at the end of the middle link
        axis: [-1, 0, 0]
        limits_deg: [-15, 90]             # published
        # The 27.5 mm distal link (published); chosen: it ends in a fingertip sphere like the
        # fingers' (the published 20 mm diameter is given for the fingertips), centred
        # 27.5 - 10 = 17.5 mm beyond TH1. Radius 8 mm chosen, under the sphere's.
        capsule: {from: [0, 0, 0], to: [0, 0, 0.0175], radius: 0.008}
    tip:
      point: [0, 0, 0.0175]               # centre of the fingertip sphere, 17.5 mm beyond TH1
      radius: 0.010                       # chosen: as the fingers' (above)
      length: 0.010                       # chosen: about the radius
