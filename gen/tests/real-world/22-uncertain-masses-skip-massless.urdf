<?xml version="1.0"?>
<!-- A UR-like chain with `<armgen><mass link="*">`: the massless ee_link and tool0 are skipped, every massive moving link gets an uncertain mass -->
<!-- warns: none -->
<robot name="star_masses">
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://star_masses/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://star_masses/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.004433333333333333" ixy="0" ixz="0" iyy="0.004433333333333333" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.09" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="l1">
    <visual>
      <geometry><mesh filename="package://star_masses/meshes/visual/l1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://star_masses/meshes/collision/l1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.010267499999999999" ixy="0" ixz="0" iyy="0.010267499999999999" iyz="0" izz="0.00666"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0.136 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="l2">
    <visual>
      <geometry><mesh filename="package://star_masses/meshes/visual/l2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://star_masses/meshes/collision/l2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <mass value="8.4"/>
      <inertia ixx="0.1339975" ixy="0" ixz="0" iyy="0.1339975" iyz="0" izz="0.01512"/>
    </inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0 -0.12 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="l3">
    <visual>
      <geometry><mesh filename="package://star_masses/meshes/visual/l3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://star_masses/meshes/collision/l3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.0312225" ixy="0" ixz="0" iyy="0.0312225" iyz="0" izz="0.00414"/>
    </inertial>
  </link>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="l3"/>
    <child link="ee_link"/>
    <origin xyz="0 0.08 0.39" rpy="0 0 0"/>
  </joint>
  <link name="ee_link">
    <visual>
      <geometry><mesh filename="package://star_masses/meshes/visual/ee_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://star_masses/meshes/collision/ee_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="tool0_joint" type="fixed">
    <parent link="l3"/>
    <child link="tool0"/>
    <origin xyz="0 0.08 0.39" rpy="0 0 0"/>
  </joint>
  <link name="tool0">
  </link>
  <armgen>
    <mass link="*" min_factor="0.8" max_factor="1.2"/>
    <armature joint="j3" value="0.05"/>
  </armgen>
</robot>
