<?xml version="1.0"?>
<!-- expect: `xyz` must have 3 numbers separated by spaces, found 2 @ 12:18 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j1" type="continuous">
    <origin xyz="0 0.1" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="a"/>
  </joint>
</robot>
