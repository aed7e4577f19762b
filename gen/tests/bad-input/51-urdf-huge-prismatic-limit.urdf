<?xml version="1.0"?>
<!-- expect: `lower` is too large (-1e7): a length may be at most 1e6 m @ 15:19 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j1" type="prismatic">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e7" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
