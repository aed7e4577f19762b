<?xml version="1.0"?>
<!-- expect: `planar`, which armgen does not support @ 11:29 -->
<robot name="bad">
  <link name="world"/>
  <link name="body">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="slide" type="planar">
    <parent link="world"/>
    <child link="body"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
