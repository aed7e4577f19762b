<?xml version="1.0"?>
<!-- An xArm-like 6-DOF arm: link_eef with mass 0 and a tiny non-zero inertia (kept, with a warning), limits ±2π -->
<!-- warns: link `link_eef` has mass 0 but a non-zero rotational inertia @ 166 -->
<robot name="xarm6">
  <link name="world">
  </link>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link_base">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link_base.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link_base.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.021 0 0.089" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="0.0055" ixy="0" ixz="0" iyy="0.0059" iyz="0" izz="0.0044"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link_base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.267" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="50" velocity="3.14"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link1">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.00022 0.02951 -0.0124" rpy="0 0 0"/>
      <mass value="2.3814"/>
      <inertia ixx="0.0058562" ixy="-1.79e-05" ixz="3.55e-06" iyy="0.0050316" iyz="-0.000888336" izz="0.003536652"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.059" upper="2.0944" effort="50" velocity="3.14"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link2">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.03881 -0.22783 0.03496" rpy="0 0 0"/>
      <mass value="2.2675"/>
      <inertia ixx="0.028319" ixy="0" ixz="0" iyy="0.0046" iyz="-0.000164" izz="0.027"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.0535 -0.2845 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.927" upper="0.19198" effort="50" velocity="3.14"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link3">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.07041 0.11631 0.0107" rpy="0 0 0"/>
      <mass value="1.875"/>
      <inertia ixx="0.0063" ixy="0" ixz="0" iyy="0.0031" iyz="0.0005" izz="0.0057"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0775 0.3425 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="50" velocity="3.14"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link4">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link4.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link4.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.00018 0.01798 -0.02291" rpy="0 0 0"/>
      <mass value="1.3192"/>
      <inertia ixx="0.004896" ixy="0" ixz="0" iyy="0.004483" iyz="0.00034" izz="0.001386"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.69297" upper="3.141592653589793" effort="50" velocity="3.14"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link5">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link5.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link5.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0651 0.03096 0.00315" rpy="0 0 0"/>
      <mass value="1.33854"/>
      <inertia ixx="0.00125" ixy="0.00036" ixz="0" iyy="0.0028" iyz="0" izz="0.0029"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.076 0.097 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="50" velocity="3.14"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="link6">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link6.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link6.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.00677 -0.01098" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="9.3e-05" ixy="0" ixz="0" iyy="5.87e-05" iyz="0" izz="0.000132"/>
    </inertial>
  </link>
  <joint name="joint_eef" type="fixed">
    <parent link="link6"/>
    <child link="link_eef"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <!-- mass 0 with a placeholder inertia -->
  <link name="link_eef">
    <visual>
      <geometry><mesh filename="package://xarm6/meshes/visual/link_eef.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://xarm6/meshes/collision/link_eef.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="1e-09" ixy="0" ixz="0" iyy="1e-09" iyz="0" izz="1e-09"/>
    </inertial>
  </link>
</robot>
