<?xml version="1.0"?>
<!-- expect: joint `tool_spin` moves no mass or inertia @ 25:3 -->
<robot name="bad">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <mass value="1.0"/>
      <origin xyz="0.2 0 0"/>
      <inertia ixx="0.001" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <link name="tool0"/>
  <link name="tool_tip">
    <inertial>
      <mass value="0"/>
      <inertia ixx="0" iyy="0" izz="0"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="tool_spin" type="continuous">
    <parent link="arm"/>
    <child link="tool0"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="tip" type="fixed">
    <parent link="tool0"/>
    <child link="tool_tip"/>
  </joint>
</robot>
