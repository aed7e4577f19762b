<?xml version="1.0"?>
<!-- A SCARA-like arm: continuous joints, a prismatic quill whose lower limit (−1e7 m) exceeds the length cap and a region for it -->
<!-- warns: the limits [-1e7, 2e-1] m of joint `j3` exceed 1e6 m @ 73 -->
<robot name="scara">
  <link name="world">
  </link>
  <joint name="world_fixed" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://scara/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://scara/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="base_link"/>
    <child link="arm1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="50" velocity="3"/>
    <dynamics damping="0.2" friction="0.1"/>
  </joint>
  <link name="arm1">
    <visual>
      <geometry><mesh filename="package://scara/meshes/visual/arm1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://scara/meshes/collision/arm1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.015"/>
    </inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="arm1"/>
    <child link="arm2"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="3"/>
    <dynamics damping="0.1" friction="0.05"/>
  </joint>
  <link name="arm2">
    <visual>
      <geometry><mesh filename="package://scara/meshes/visual/arm2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://scara/meshes/collision/arm2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.125 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <!-- a "no lower limit" of −1e7 m -->
  <joint name="j3" type="prismatic">
    <parent link="arm2"/>
    <child link="quill"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1e7" upper="0.2" effort="100" velocity="0.5"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <link name="quill">
    <visual>
      <geometry><mesh filename="package://scara/meshes/visual/quill.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://scara/meshes/collision/quill.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0017" ixy="0" ixz="0" iyy="0.0017" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <joint name="j4" type="continuous">
    <parent link="quill"/>
    <child link="tool_flange"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="5" velocity="6"/>
  </joint>
  <link name="tool_flange">
    <visual>
      <geometry><mesh filename="package://scara/meshes/visual/tool_flange.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://scara/meshes/collision/tool_flange.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5e-05" ixy="0" ixz="0" iyy="5e-05" iyz="0" izz="8e-05"/>
    </inertial>
  </link>
  <joint name="tool0_joint" type="fixed">
    <parent link="tool_flange"/>
    <child link="tool0"/>
    <origin xyz="0 0 -0.02" rpy="0 0 0"/>
  </joint>
  <link name="tool0">
  </link>
  <armgen>
    <region joint="j3" q="0 0.2"/>
  </armgen>
</robot>
