<?xml version="1.0"?>
<!-- expect: `value` must be a number, found `heavy` @ 7:20 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="heavy"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base"/>
    <child link="a"/>
  </joint>
</robot>
