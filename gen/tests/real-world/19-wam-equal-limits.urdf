<?xml version="1.0"?>
<!-- A Barrett-WAM-like 4-DOF arm: a world link, a massless wrist frame, continuous joints written as revolute with ±1e16 and equal limits mixed -->
<!-- warns: the limits of revolute joint `wam_j3` are equal @ 73 -->
<robot name="wam4">
  <link name="world">
  </link>
  <joint name="wam_fixed" type="fixed">
    <parent link="world"/>
    <child link="wam_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="wam_base">
    <visual>
      <geometry><mesh filename="package://wam4/meshes/visual/wam_base.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://wam4/meshes/collision/wam_base.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.14 -0.0003 -0.07" rpy="0 0 0"/>
      <mass value="9.97"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.09" iyz="0" izz="0.06"/>
    </inertial>
  </link>
  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_l1"/>
    <origin xyz="0 0 0.346" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="2"/>
    <dynamics damping="1.9" friction="0"/>
  </joint>
  <link name="wam_l1">
    <visual>
      <geometry><mesh filename="package://wam4/meshes/visual/wam_l1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://wam4/meshes/collision/wam_l1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0044 0.1219 -0.0007" rpy="0 0 0"/>
      <mass value="10.77"/>
      <inertia ixx="0.1348" ixy="-0.0012" ixz="0.0002" iyy="0.1134" iyz="-0.0022" izz="0.0901"/>
    </inertial>
  </link>
  <joint name="wam_j2" type="revolute">
    <parent link="wam_l1"/>
    <child link="wam_l2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="60" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_l2">
    <visual>
      <geometry><mesh filename="package://wam4/meshes/visual/wam_l2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://wam4/meshes/collision/wam_l2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0024 -0.0154 0.031" rpy="0 0 0"/>
      <mass value="3.87"/>
      <inertia ixx="0.0214" ixy="0.0002" ixz="-0.0002" iyy="0.0155" iyz="-0.0028" izz="0.0105"/>
    </inertial>
  </link>
  <!-- equal limits: "no limit" -->
  <joint name="wam_j3" type="revolute">
    <parent link="wam_l2"/>
    <child link="wam_l3"/>
    <origin xyz="0 0 0.55" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="30" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_l3">
    <visual>
      <geometry><mesh filename="package://wam4/meshes/visual/wam_l3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://wam4/meshes/collision/wam_l3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0387 0.2174 0" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0593" ixy="-0.0026" ixz="0" iyy="0.0029" iyz="0" izz="0.0597"/>
    </inertial>
  </link>
  <joint name="wam_j4" type="revolute">
    <parent link="wam_l3"/>
    <child link="wam_l4"/>
    <origin xyz="0.045 -0.55 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_l4">
    <visual>
      <geometry><mesh filename="package://wam4/meshes/visual/wam_l4.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://wam4/meshes/collision/wam_l4.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0055 0.0001 0.1413" rpy="0 0 0"/>
      <mass value="1.07"/>
      <inertia ixx="0.0186" ixy="0" ixz="0.0001" iyy="0.019" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="wam_wrist_frame" type="fixed">
    <parent link="wam_l4"/>
    <child link="wam_wrist"/>
    <origin xyz="-0.045 0 0.35" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="wam_wrist">
  </link>
</robot>
