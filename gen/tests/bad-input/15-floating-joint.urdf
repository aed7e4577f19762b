<?xml version="1.0"?>
<!-- expect: joint `free` is `floating`, which armgen does not support @ 11:28 -->
<robot name="bad">
  <link name="world"/>
  <link name="body">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="free" type="floating">
    <parent link="world"/>
    <child link="body"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
