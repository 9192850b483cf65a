<?xml version="1.0"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- Bad input for tests: finger link f_link1 has a box collision (only cylinders and spheres
     are supported on finger links). -->
<robot name="box_link_hand">
  <link name="palm"/>
  <joint name="f_j1" type="revolute">
    <parent link="palm"/>
    <child link="f_link1"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="f_link1">
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><box size="0.01 0.01 0.05"/></geometry>
    </collision>
  </link>
</robot>
