<?xml version="1.0"?>
<!-- A KUKA-iiwa-like 7-DOF arm: a massless iiwa_link_ee, one joint limit written as ±1e16, an effort of 1e16 -->
<!-- warns: of joint `iiwa_joint_7` exceed 1e12, so they are read as @ 158 -->
<!-- warns: the `effort` limit 1e16 of joint `iiwa_joint_7` exceeds 1e12 @ 158 -->
<robot name="iiwa7">
  <link name="world">
  </link>
  <joint name="world_iiwa_joint" type="fixed">
    <parent link="world"/>
    <child link="iiwa_link_0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="iiwa_link_0">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_0.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_0.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.1 0 0.07" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="320" velocity="1.71"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_1">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.03 0.12" rpy="0 0 0"/>
      <mass value="3.4525"/>
      <inertia ixx="0.02183" ixy="0" ixz="0" iyy="0.007703" iyz="-0.003887" izz="0.02083"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.19" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" effort="320" velocity="1.71"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_2">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0003 0.059 0.042" rpy="0 0 0"/>
      <mass value="3.4821"/>
      <inertia ixx="0.02076" ixy="0" ixz="-0.003626" iyy="0.02179" iyz="0" izz="0.00779"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0.21 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="176" velocity="1.71"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_3">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.03 0.13" rpy="0 0 0"/>
      <mass value="4.05623"/>
      <inertia ixx="0.03204" ixy="0" ixz="0" iyy="0.00972" iyz="0.006227" izz="0.03042"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.19" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" effort="176" velocity="1.71"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_4">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_4.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_4.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.067 0.034" rpy="0 0 0"/>
      <mass value="3.4822"/>
      <inertia ixx="0.02178" ixy="0" ixz="0" iyy="0.02075" iyz="-0.003625" izz="0.007785"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0.21 0" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9671" upper="2.9671" effort="110" velocity="1.71"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_5">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_5.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_5.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0001 0.021 0.076" rpy="0 0 0"/>
      <mass value="2.1633"/>
      <inertia ixx="0.01287" ixy="0" ixz="0" iyy="0.005708" iyz="-0.003946" izz="0.01112"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0.0607 0.19" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0944" upper="2.0944" effort="40" velocity="1.71"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_6">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_6.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_6.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.0006 0.0004" rpy="0 0 0"/>
      <mass value="2.3466"/>
      <inertia ixx="0.006509" ixy="0" ixz="0" iyy="0.006259" iyz="0.00031891" izz="0.004527"/>
    </inertial>
  </link>
  <!-- "no limit" written as ±1e16, and an effort of 1e16 -->
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0.081 0.0607" rpy="-1.5707963267948966 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e16" upper="1e16" effort="1e16" velocity="2.3"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="iiwa_link_7">
    <visual>
      <geometry><mesh filename="package://iiwa7/meshes/visual/iiwa_link_7.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://iiwa7/meshes/collision/iiwa_link_7.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="3.129"/>
      <inertia ixx="0.01464" ixy="0.0005912" ixz="0" iyy="0.01465" iyz="0" izz="0.002872"/>
    </inertial>
  </link>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="iiwa_link_ee">
  </link>
</robot>
