<?xml version="1.0"?>
<!-- A UR10-like arm whose wrist limits are written 0 0 (a common "no limit") -->
<!-- warns: the limits of revolute joint `wrist_2_joint` are equal @ 116 -->
<!-- warns: the limits of revolute joint `wrist_3_joint` are equal @ 137 -->
<robot name="ur10">
  <link name="world">
  </link>
  <!-- the arm bolted to the world -->
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.004433333333333333" ixy="0" ixz="0" iyy="0.004433333333333333" iyz="0" izz="0.0072"/>
    </inertial>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1273" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="shoulder_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/shoulder_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/shoulder_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="7.778"/>
      <inertia ixx="0.021583949999999994" ixy="0" ixz="0" iyy="0.021583949999999994" iyz="0" izz="0.0140004"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_arm_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/upper_arm_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/upper_arm_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.306" rpy="0 0 0"/>
      <mass value="12.93"/>
      <inertia ixx="0.41520815999999994" ixy="0" ixz="0" iyy="0.41520815999999994" iyz="0" izz="0.023273999999999996"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.612" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="forearm_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/forearm_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/forearm_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.28615" rpy="0 0 0"/>
      <mass value="3.87"/>
      <inertia ixx="0.109110551025" ixy="0" ixz="0" iyy="0.109110551025" iyz="0" izz="0.006965999999999999"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.5723" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_1_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/wrist_1_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/wrist_1_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.96"/>
      <inertia ixx="0.004116" ixy="0" ixz="0" iyy="0.004116" iyz="0" izz="0.003528"/>
    </inertial>
  </link>
  <!-- limits written as 0 0: "no limit" -->
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.163941 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/wrist_2_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/wrist_2_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.96"/>
      <inertia ixx="0.004116" ixy="0" ixz="0" iyy="0.004116" iyz="0" izz="0.003528"/>
    </inertial>
  </link>
  <!-- no lower/upper at all: 0 0 -->
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.1157" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/wrist_3_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/wrist_3_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.202"/>
      <inertia ixx="0.00012919583333333335" ixy="0" ixz="0" iyy="0.00012919583333333335" iyz="0" izz="0.00020452500000000002"/>
    </inertial>
  </link>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0.0922 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <!-- a massless frame with an explicit zero inertial -->
  <link name="ee_link">
    <visual>
      <geometry><mesh filename="package://ur10/meshes/visual/ee_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur10/meshes/collision/ee_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0922 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <!-- the tool flange: no inertial -->
  <link name="tool0">
  </link>
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 -3.141592653589793"/>
  </joint>
  <!-- ROS-Industrial base frame -->
  <link name="base">
  </link>
</robot>
