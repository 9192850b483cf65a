<?xml version="1.0"?>
<!-- dexplan test hand: one finger whose distal joint is coupled to its middle joint by a
     URDF <mimic> (angle = 0.8 x middle + 0.1 rad), like the Shadow hand's J1/J2.
     coupled_finger_native.yaml is the same hand in the native format. -->
<robot name="coupled_finger">
  <link name="palm">
    <collision><geometry><box size="0.1 0.1 0.02"/></geometry><origin xyz="0 0 -0.01"/></collision>
  </link>
  <joint name="abduction" type="revolute">
    <parent link="palm"/>
    <child link="knuckle"/>
    <origin xyz="0.03 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <link name="knuckle"/>
  <joint name="proximal" type="revolute">
    <parent link="knuckle"/>
    <child link="proximal_link"/>
    <origin xyz="0 0 0.01"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="proximal_link">
    <collision><origin xyz="0 0 0.02"/><geometry><cylinder radius="0.008" length="0.04"/></geometry></collision>
  </link>
  <joint name="middle" type="revolute">
    <parent link="proximal_link"/>
    <child link="middle_link"/>
    <origin xyz="0 0 0.04"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <link name="middle_link">
    <collision><origin xyz="0 0 0.0125"/><geometry><cylinder radius="0.007" length="0.025"/></geometry></collision>
  </link>
  <joint name="distal" type="revolute">
    <parent link="middle_link"/>
    <child link="distal_link"/>
    <origin xyz="0 0 0.025"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.1" effort="1" velocity="1"/>
    <mimic joint="middle" multiplier="0.8" offset="0.1"/>
  </joint>
  <link name="distal_link">
    <collision><origin xyz="0 0 0.016"/><geometry><sphere radius="0.006"/></geometry></collision>
  </link>
</robot>
