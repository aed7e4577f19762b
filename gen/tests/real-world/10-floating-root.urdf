<?xml version="1.0"?>
<!-- A description written for a mobile base: a floating joint from the root, read as a fixed base -->
<!-- warns: joint `odom_to_base` is `floating` from the root link @ 8 -->
<robot name="mobile_base_arm">
  <link name="odom">
  </link>
  <!-- the floating base of the vendor file -->
  <joint name="odom_to_base" type="floating">
    <parent link="odom"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://mobile_base_arm/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://mobile_base_arm/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="0.5" iyz="0" izz="0.8"/>
    </inertial>
  </link>
  <joint name="arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="arm_base"/>
    <origin xyz="0.2 0 0.3" rpy="0 0 0"/>
  </joint>
  <link name="arm_base">
  </link>
  <joint name="joint1" type="revolute">
    <parent link="arm_base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="30" velocity="2"/>
  </joint>
  <link name="link1">
    <visual>
      <geometry><mesh filename="package://mobile_base_arm/meshes/visual/link1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://mobile_base_arm/meshes/collision/link1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="30" velocity="2"/>
  </joint>
  <link name="link2">
    <visual>
      <geometry><mesh filename="package://mobile_base_arm/meshes/visual/link2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://mobile_base_arm/meshes/collision/link2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3"/>
  </joint>
  <link name="link3">
    <visual>
      <geometry><mesh filename="package://mobile_base_arm/meshes/visual/link3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://mobile_base_arm/meshes/collision/link3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
</robot>
