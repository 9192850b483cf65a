<?xml version="1.0"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- dexplan test hand: a box palm and two fingers.
     Finger a: two fixed mount joints (move the base to x = +3 cm, then turn it 180 deg
     about z), revolute abduction and proximal joints, a fixed spacer (turned 90 deg about z,
     carrying a sphere), a continuous distal joint and a fixed tip link with a sphere.
     Finger b: two revolute flexion joints straight from the palm and a fixed tip link turned
     90 deg about y. Every length is chosen so that the fingertips can be computed by hand
     (see tests/core/hand_loader_test.cc). two_finger_hand_native.yaml is the same hand in
     dexplan's native format. -->
<robot name="two_finger_test_hand">
  <link name="palm">
    <visual>
      <geometry><box size="0.1 0.08 0.02"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.02"/></geometry>
    </collision>
  </link>

  <!-- Finger a -->
  <!-- Two fixed joints in a row, a shift then a turn: their order matters. -->
  <joint name="a_mount_shift" type="fixed">
    <parent link="palm"/>
    <child link="a_mount_shifted"/>
    <origin xyz="0.03 0 0"/>
  </joint>
  <link name="a_mount_shifted"/>
  <joint name="a_mount_turn" type="fixed">
    <parent link="a_mount_shifted"/>
    <child link="a_mount"/>
    <origin rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="a_mount"/>
  <joint name="a_abduction" type="revolute">
    <parent link="a_mount"/>
    <child link="a_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="a_knuckle">
    <collision>
      <origin xyz="0 0 0.005"/>
      <geometry><cylinder length="0.01" radius="0.008"/></geometry>
    </collision>
  </link>
  <joint name="a_proximal" type="revolute">
    <parent link="a_knuckle"/>
    <child link="a_proximal_link"/>
    <origin xyz="0 0 0.01"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="a_proximal_link">
    <collision>
      <origin xyz="0 0 0.02"/>
      <geometry><cylinder length="0.04" radius="0.008"/></geometry>
    </collision>
  </link>
  <joint name="a_spacer" type="fixed">
    <parent link="a_proximal_link"/>
    <child link="a_spacer_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="a_spacer_link">
    <collision>
      <geometry><sphere radius="0.007"/></geometry>
    </collision>
  </link>
  <joint name="a_distal" type="continuous">
    <parent link="a_spacer_link"/>
    <child link="a_distal_link"/>
    <origin xyz="0 0 0.002"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="a_distal_link">
    <collision>
      <origin xyz="0 0 0.015"/>
      <geometry><cylinder length="0.03" radius="0.006"/></geometry>
    </collision>
  </link>
  <joint name="a_tip_joint" type="fixed">
    <parent link="a_distal_link"/>
    <child link="a_tip"/>
    <origin xyz="0 0 0.03"/>
  </joint>
  <link name="a_tip">
    <collision>
      <geometry><sphere radius="0.006"/></geometry>
    </collision>
  </link>

  <!-- Finger b -->
  <joint name="b_j1" type="revolute">
    <parent link="palm"/>
    <child link="b_link1"/>
    <origin xyz="-0.03 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="b_link1">
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><cylinder length="0.05" radius="0.007"/></geometry>
    </collision>
  </link>
  <joint name="b_j2" type="revolute">
    <parent link="b_link1"/>
    <child link="b_link2"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.8" effort="1" velocity="1"/>
  </joint>
  <link name="b_link2">
    <collision>
      <origin xyz="0 0 0.015"/>
      <geometry><cylinder length="0.03" radius="0.006"/></geometry>
    </collision>
  </link>
  <joint name="b_tip_joint" type="fixed">
    <parent link="b_link2"/>
    <child link="b_tip"/>
    <origin xyz="0 0 0.03" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="b_tip"/>
</robot>
