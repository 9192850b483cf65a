# dexplan test hand, URDF-reference format: two_finger_hand.urdf with the palm 10 cm above
# the world origin. two_finger_hand_native.yaml is the same hand in the native format.
name: two_finger_test
urdf: two_finger_hand.urdf
root_link: palm
palm_pose: {xyz: [0, 0, 0.1]}
fingers:
  - name: a
    tip_link: a_tip
  - name: b
    tip_link: b_tip
    tip_offset: [0.01, 0, 0]             # in b_tip, whose x axis is b_link2's -z
    tip_length: 0.01
