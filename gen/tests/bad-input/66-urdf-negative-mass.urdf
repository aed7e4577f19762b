<?xml version="1.0"?>
<!-- expect: the mass of link `a` is negative (-0.5) @ 7:20 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="-0.5"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
