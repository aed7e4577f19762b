<?xml version="1.0"?>
<!-- A three-joint wrist whose first two links are massless frames: every joint still moves the last link's inertia -->
<!-- warns: none -->
<robot name="massless_chain">
  <link name="base">
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/>
    <child link="yaw_frame"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <link name="yaw_frame">
    <visual>
      <geometry><mesh filename="package://massless_chain/meshes/visual/yaw_frame.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://massless_chain/meshes/collision/yaw_frame.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="pitch" type="revolute">
    <parent link="yaw_frame"/>
    <child link="pitch_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
  </joint>
  <link name="pitch_frame">
  </link>
  <joint name="roll" type="continuous">
    <parent link="pitch_frame"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3"/>
  </joint>
  <link name="tool">
    <visual>
      <geometry><mesh filename="package://massless_chain/meshes/visual/tool.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://massless_chain/meshes/collision/tool.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.08 0.01 0.005" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0004" ixy="1e-05" ixz="0" iyy="0.0006" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="tool_tip" type="fixed">
    <parent link="tool"/>
    <child link="tcp"/>
    <origin xyz="0.15 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tcp">
  </link>
</robot>
