<?xml version="1.0"?>
<!-- expect: duplicate link name `a` @ 11:15 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <link name="a"/>
</robot>
