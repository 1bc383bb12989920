<?xml version="1.0"?>
<!-- A planar 2R arm (tests/collision/collision_free_ik_test.cpp): two revolute joints about z,
     links of 0.4 m and 0.3 m along x. A position in its plane has two IK solutions, elbow left
     and elbow right. -->
<robot name="planar_arm">
  <link name="base_link"/>
  <link name="link_1">
    <collision>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <collision>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="1" velocity="1"/>
  </joint>
  <joint name="tool0_joint" type="fixed">
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="tool0"/>
  </joint>
</robot>
