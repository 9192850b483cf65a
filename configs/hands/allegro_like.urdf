<?xml version="1.0"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- An Allegro-Hand-V4-like hand (issue H): configs/hands/allegro_like.yaml in the URDF
     form that dexplan reads (docs/hand-format.md, "URDF-reference format"); the two files
     are the same hand, and that file's comments say where each number comes from (the Allegro
     Hand V4 published specifications as quoted in issue H; the choices marked "(ours)"
     there are ours). Not derived from a vendor model file.
     Frames: the palm link is the palm frame H (fingers along +z, their row along y, palm face
     -x; allegro_like_urdf.yaml mounts it palm up). A capsule of the native file, from
     (0, 0, 0) to (0, 0, L) in a link frame, is a cylinder of length L centred at (0, 0, L/2);
     each fingertip is a fixed tip link at the sphere's centre whose one collision element is
     the 12 mm fingertip sphere (tip_radius: sphere). Effort and velocity limits are
     placeholders (urdfdom wants them; dexplan does not use them). Angles in radians. -->
<robot name="allegro_like">
  <link name="palm">
    <!-- 95 mm tall (published); 30 mm thick, 110 mm wide (ours) -->
    <collision>
      <origin xyz="0.003 0 -0.0475" rpy="0 0 0"/>
      <geometry><box size="0.03 0.11 0.095"/></geometry>
    </collision>
  </link>

  <!-- Index finger: base at y = +43.5 mm, tilted 5 deg outwards (published) -->
  <joint name="index_abduction" type="revolute">
    <parent link="palm"/>
    <child link="index_knuckle"/>
    <origin xyz="0 0.0435 0" rpy="-0.08726646259971647 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.57" upper="0.57" effort="1" velocity="1"/>
  </joint>
  <link name="index_knuckle">
    <collision>
      <origin xyz="0 0 0.0082"/>
      <geometry><cylinder length="0.0164" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="index_proximal" type="revolute">
    <parent link="index_knuckle"/>
    <child link="index_proximal_link"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.296" upper="1.71" effort="1" velocity="1"/>
  </joint>
  <link name="index_proximal_link">
    <collision>
      <origin xyz="0 0 0.027"/>
      <geometry><cylinder length="0.054" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="index_middle" type="revolute">
    <parent link="index_proximal_link"/>
    <child link="index_middle_link"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.274" upper="1.809" effort="1" velocity="1"/>
  </joint>
  <link name="index_middle_link">
    <collision>
      <origin xyz="0 0 0.0192"/>
      <geometry><cylinder length="0.0384" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="index_distal" type="revolute">
    <parent link="index_middle_link"/>
    <child link="index_distal_link"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.327" upper="1.718" effort="1" velocity="1"/>
  </joint>
  <link name="index_distal_link">
    <collision>
      <origin xyz="0 0 0.01335"/>
      <geometry><cylinder length="0.0267" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_distal_link"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.0267"/>
  </joint>
  <link name="index_tip">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- Middle finger: base at y = 0 (published) -->
  <joint name="middle_abduction" type="revolute">
    <parent link="palm"/>
    <child link="middle_knuckle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.57" upper="0.57" effort="1" velocity="1"/>
  </joint>
  <link name="middle_knuckle">
    <collision>
      <origin xyz="0 0 0.0082"/>
      <geometry><cylinder length="0.0164" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="middle_proximal" type="revolute">
    <parent link="middle_knuckle"/>
    <child link="middle_proximal_link"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.296" upper="1.71" effort="1" velocity="1"/>
  </joint>
  <link name="middle_proximal_link">
    <collision>
      <origin xyz="0 0 0.027"/>
      <geometry><cylinder length="0.054" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="middle_middle" type="revolute">
    <parent link="middle_proximal_link"/>
    <child link="middle_middle_link"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.274" upper="1.809" effort="1" velocity="1"/>
  </joint>
  <link name="middle_middle_link">
    <collision>
      <origin xyz="0 0 0.0192"/>
      <geometry><cylinder length="0.0384" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="middle_distal" type="revolute">
    <parent link="middle_middle_link"/>
    <child link="middle_distal_link"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.327" upper="1.718" effort="1" velocity="1"/>
  </joint>
  <link name="middle_distal_link">
    <collision>
      <origin xyz="0 0 0.01335"/>
      <geometry><cylinder length="0.0267" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_distal_link"/>
    <child link="middle_tip"/>
    <origin xyz="0 0 0.0267"/>
  </joint>
  <link name="middle_tip">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- Ring finger: base at y = -43.5 mm, tilted 5 deg outwards (published) -->
  <joint name="ring_abduction" type="revolute">
    <parent link="palm"/>
    <child link="ring_knuckle"/>
    <origin xyz="0 -0.0435 0" rpy="0.08726646259971647 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.57" upper="0.57" effort="1" velocity="1"/>
  </joint>
  <link name="ring_knuckle">
    <collision>
      <origin xyz="0 0 0.0082"/>
      <geometry><cylinder length="0.0164" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="ring_proximal" type="revolute">
    <parent link="ring_knuckle"/>
    <child link="ring_proximal_link"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.296" upper="1.71" effort="1" velocity="1"/>
  </joint>
  <link name="ring_proximal_link">
    <collision>
      <origin xyz="0 0 0.027"/>
      <geometry><cylinder length="0.054" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="ring_middle" type="revolute">
    <parent link="ring_proximal_link"/>
    <child link="ring_middle_link"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.274" upper="1.809" effort="1" velocity="1"/>
  </joint>
  <link name="ring_middle_link">
    <collision>
      <origin xyz="0 0 0.0192"/>
      <geometry><cylinder length="0.0384" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="ring_distal" type="revolute">
    <parent link="ring_middle_link"/>
    <child link="ring_distal_link"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.327" upper="1.718" effort="1" velocity="1"/>
  </joint>
  <link name="ring_distal_link">
    <collision>
      <origin xyz="0 0 0.01335"/>
      <geometry><cylinder length="0.0267" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_distal_link"/>
    <child link="ring_tip"/>
    <origin xyz="0 0 0.0267"/>
  </joint>
  <link name="ring_tip">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- Thumb: base at (-18.2, 19.3, -46.0) mm (published), turned as in allegro_like.yaml -->
  <joint name="thumb_mount" type="fixed">
    <parent link="palm"/>
    <child link="thumb_base"/>
    <origin xyz="-0.0182 0.0193 -0.046" rpy="0 -2.0943951023931953 0"/>
  </joint>
  <link name="thumb_base"/>
  <joint name="thumb_rotation" type="revolute">
    <parent link="thumb_base"/>
    <child link="thumb_bracket"/>
    <origin xyz="0 0 0" rpy="0 0 0.5759586531581288"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0.363" upper="1.496" effort="1" velocity="1"/>
  </joint>
  <link name="thumb_bracket">
    <collision>
      <origin xyz="0 0 0.005"/>
      <geometry><cylinder length="0.01" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="thumb_abduction" type="revolute">
    <parent link="thumb_bracket"/>
    <child link="thumb_abduction_link"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.205" upper="1.263" effort="1" velocity="1"/>
  </joint>
  <link name="thumb_abduction_link">
    <collision>
      <origin xyz="0 0 0.00885"/>
      <geometry><cylinder length="0.0177" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="thumb_proximal" type="revolute">
    <parent link="thumb_abduction_link"/>
    <child link="thumb_proximal_link"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.289" upper="1.744" effort="1" velocity="1"/>
  </joint>
  <link name="thumb_proximal_link">
    <collision>
      <origin xyz="0 0 0.0257"/>
      <geometry><cylinder length="0.0514" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="thumb_distal" type="revolute">
    <parent link="thumb_proximal_link"/>
    <child link="thumb_distal_link"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.262" upper="1.819" effort="1" velocity="1"/>
  </joint>
  <link name="thumb_distal_link">
    <collision>
      <origin xyz="0 0 0.02115"/>
      <geometry><cylinder length="0.0423" radius="0.0095"/></geometry>
    </collision>
  </link>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_distal_link"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.0423"/>
  </joint>
  <link name="thumb_tip">
    <collision>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
</robot>
