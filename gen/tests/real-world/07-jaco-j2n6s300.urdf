<?xml version="1.0"?>
<!-- A Kinova-Jaco-like 6-DOF arm (j2n6s300): world and root links, continuous wrist joints, offset limits, a massless end effector, a three-finger hand (moving fingers on branches, fixed tips) -->
<!-- warns: none -->
<robot name="j2n6s300">
  <link name="world">
  </link>
  <joint name="connect_root_and_world" type="fixed">
    <parent link="world"/>
    <child link="root"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="root">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/root.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/root.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.1255" rpy="0 0 0"/>
      <mass value="0.46784"/>
      <inertia ixx="0.000951270861568" ixy="0" ixz="0" iyy="0.000951270861568" iyz="0" izz="0.000374272"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_base" type="fixed">
    <parent link="root"/>
    <child link="j2n6s300_link_base"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_base">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_base.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_base.stl"/></geometry>
    </collision>
  </link>
  <joint name="j2n6s300_joint_1" type="continuous">
    <parent link="j2n6s300_link_base"/>
    <child link="j2n6s300_link_1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="0.6283"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="j2n6s300_link_1">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.002 -0.0605" rpy="0 0 0"/>
      <mass value="0.7477"/>
      <inertia ixx="0.00152031725204" ixy="0" ixz="0" iyy="0.00152031725204" iyz="0" izz="0.00059816"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_2" type="revolute">
    <parent link="j2n6s300_link_1"/>
    <child link="j2n6s300_link_2"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.820304748437" upper="5.46288055874" effort="80" velocity="0.6283"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="j2n6s300_link_2">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.2065 -0.01" rpy="0 0 0"/>
      <mass value="0.99"/>
      <inertia ixx="0.010502207991" ixy="0" ixz="0" iyy="0.000792" iyz="0" izz="0.010502207991"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_3" type="revolute">
    <parent link="j2n6s300_link_2"/>
    <child link="j2n6s300_link_3"/>
    <origin xyz="0 -0.41 0" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.331612557879" upper="5.9515727493" effort="40" velocity="0.6283"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="j2n6s300_link_3">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.081 -0.0086" rpy="0 0 0"/>
      <mass value="0.6763"/>
      <inertia ixx="0.00142022431908" ixy="0" ixz="0" iyy="0.000304335" iyz="0" izz="0.00142022431908"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_4" type="continuous">
    <parent link="j2n6s300_link_3"/>
    <child link="j2n6s300_link_4"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="j2n6s300_link_4">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_4.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_4.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.037 -0.0642" rpy="0 0 0"/>
      <mass value="0.426367"/>
      <inertia ixx="7.734969059e-05" ixy="0" ixz="0" iyy="7.734969059e-05" iyz="0" izz="0.0001428"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_5" type="continuous">
    <parent link="j2n6s300_link_4"/>
    <child link="j2n6s300_link_5"/>
    <origin xyz="0 -0.03703 -0.06414" rpy="1.0472 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="j2n6s300_link_5">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_5.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_5.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 -0.037 -0.0642" rpy="0 0 0"/>
      <mass value="0.426367"/>
      <inertia ixx="7.734969059e-05" ixy="0" ixz="0" iyy="7.734969059e-05" iyz="0" izz="0.0001428"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_6" type="continuous">
    <parent link="j2n6s300_link_5"/>
    <child link="j2n6s300_link_6"/>
    <origin xyz="0 -0.03703 -0.06414" rpy="1.0472 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="0.8377"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="j2n6s300_link_6">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_6.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_6.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.99"/>
      <inertia ixx="0.0003453236187" ixy="0" ixz="0" iyy="0.0003453236187" iyz="0" izz="0.0005816"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_end_effector" type="fixed">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.141592653589793 0 0"/>
  </joint>
  <!-- massless end-effector frame -->
  <link name="j2n6s300_end_effector">
  </link>
  <!-- finger 1: a moving revolute joint, a branch of the hand -->
  <joint name="j2n6s300_joint_finger_1" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_1"/>
    <origin xyz="0.00279 0.03126 -0.11467" rpy="-1.7983 1.5708 -1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_1">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_finger_1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_finger_1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_tip_1" type="fixed">
    <parent link="j2n6s300_link_finger_1"/>
    <child link="j2n6s300_link_finger_tip_1"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_1">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_finger_tip_1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_finger_tip_1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_2" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_2"/>
    <origin xyz="0.02226 -0.02707 -0.11482" rpy="-1.6593 -1.5708 -1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_2">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_finger_2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_finger_2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_tip_2" type="fixed">
    <parent link="j2n6s300_link_finger_2"/>
    <child link="j2n6s300_link_finger_tip_2"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_2">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_finger_tip_2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_finger_tip_2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_3" type="revolute">
    <parent link="j2n6s300_link_6"/>
    <child link="j2n6s300_link_finger_3"/>
    <origin xyz="-0.02226 -0.02707 -0.11482" rpy="-1.4823 1.5708 1.5708"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.51" effort="2" velocity="1"/>
  </joint>
  <link name="j2n6s300_link_finger_3">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_finger_3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_finger_3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
  <joint name="j2n6s300_joint_finger_tip_3" type="fixed">
    <parent link="j2n6s300_link_finger_3"/>
    <child link="j2n6s300_link_finger_tip_3"/>
    <origin xyz="0.044 -0.003 0" rpy="0 0 0"/>
  </joint>
  <link name="j2n6s300_link_finger_tip_3">
    <visual>
      <geometry><mesh filename="package://j2n6s300/meshes/visual/j2n6s300_link_finger_tip_3.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://j2n6s300/meshes/collision/j2n6s300_link_finger_tip_3.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.022 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="7.8999684e-07" ixy="0" ixz="0" iyy="7.8999684e-07" iyz="0" izz="8e-08"/>
    </inertial>
  </link>
</robot>
