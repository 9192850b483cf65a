<?xml version="1.0"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- Bad input for tests: finger f has a prismatic joint, which dexplan does not support. -->
<robot name="prismatic_hand">
  <link name="palm"/>
  <joint name="f_slide" type="prismatic">
    <parent link="palm"/>
    <child link="f_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.02" effort="1" velocity="1"/>
  </joint>
  <link name="f_link1"/>
  <joint name="f_j2" type="revolute">
    <parent link="f_link1"/>
    <child link="f_tip"/>
    <origin xyz="0 0 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="f_tip"/>
</robot>
