<?xml version="1.0"?>
<!-- Bad fixture: the <link name="link_1"> element is never closed (the error is on line 9). -->
<robot name="broken_xml">
  <link name="base_link"/>
  <link name="link_1">
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="link_1"/>
</robot>
