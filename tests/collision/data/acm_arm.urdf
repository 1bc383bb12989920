<?xml version="1.0"?>
<!-- A test arm whose allowed-collision matrix is known (tests/collision/acm_test.cpp):
     base_link - link_1 (column, turns about z) - mount (no geometry) - link_2 (arm, pitch).
     bracket (fixed to the base, inside the column below the base top) and foot (fixed to the
     base, 1 m away). Expected: adjacent base_link/link_1, link_1/link_2 (through mount),
     base_link/bracket, base_link/foot; always link_1/bracket; never link_2/bracket,
     link_1/foot, link_2/foot, bracket/foot; checked base_link/link_2 (the arm reaches the base
     for joint_2 in about [1.03, 2.11] rad, a fifth of its range). -->
<robot name="acm_arm">
  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.2 0.2 0.1"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.6"/></geometry>
    </collision>
  </link>
  <link name="mount"/>
  <link name="link_2">
    <collision>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.05 0.05"/></geometry>
    </collision>
  </link>
  <link name="bracket">
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <link name="foot">
    <collision>
      <origin xyz="-1 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/>
  </joint>
  <joint name="mount_joint" type="fixed">
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="mount"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="mount"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="1" velocity="1"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="tool0"/>
  </joint>
  <joint name="bracket_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="bracket"/>
  </joint>
  <joint name="foot_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="foot"/>
  </joint>
</robot>
