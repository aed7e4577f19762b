<?xml version="1.0"?>
<!-- expect: link `tool` is massless (mass 0), so `min_factor` and `max_factor` give no range @ 29:5 -->
<robot name="bad">
  <link name="base"/>
  <link name="a">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <link name="tool">
    <inertial>
      <mass value="0"/>
      <inertia ixx="0" iyy="0" izz="0"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="a"/>
    <child link="tool"/>
    <origin xyz="0.1 0 0"/>
  </joint>
  <armgen>
    <mass link="tool" min_factor="0.8" max_factor="1.2"/>
  </armgen>
</robot>
