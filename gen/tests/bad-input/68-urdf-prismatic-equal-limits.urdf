<?xml version="1.0"?>
<!-- expect: the `lower` limit (0) of joint `slide` is not below its `upper` limit (0) @ 15:5 -->
<robot name="bad">
  <link name="base"/>
  <link name="carriage">
    <inertial>
      <mass value="2.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="base"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="100" velocity="0.5"/>
  </joint>
</robot>
