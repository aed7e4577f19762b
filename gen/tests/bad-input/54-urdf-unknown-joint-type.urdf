<?xml version="1.0"?>
<!-- expect: unknown joint type `hinge` for joint `j1` @ 11:26 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j1" type="hinge">
    <parent link="base"/>
    <child link="a"/>
  </joint>
</robot>
