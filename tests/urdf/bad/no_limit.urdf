<?xml version="1.0"?>
<!-- Bad fixture: a revolute joint without <limit> (urdfdom rejects the file). -->
<robot name="no_limit">
  <link name="base_link"/>
  <link name="link_1"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
  </joint>
</robot>
