<?xml version="1.0"?>
<!-- A UR3-like arm with the joint_limited ±π variant and no world link -->
<!-- warns: none -->
<robot name="ur3">
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/base_link.stl"/></geometry>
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
    <origin xyz="0 0 0.1519" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="shoulder_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/shoulder_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/shoulder_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.005549999999999999" ixy="0" ixz="0" iyy="0.005549999999999999" iyz="0" izz="0.0036"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="upper_arm_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/upper_arm_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/upper_arm_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.121825" rpy="0 0 0"/>
      <mass value="3.42"/>
      <inertia ixx="0.019997116912499998" ixy="0" ixz="0" iyy="0.019997116912499998" iyz="0" izz="0.006155999999999999"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.24365" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="forearm_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/forearm_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/forearm_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.106625" rpy="0 0 0"/>
      <mass value="1.26"/>
      <inertia ixx="0.005908934062499999" ixy="0" ixz="0" iyy="0.005908934062499999" iyz="0" izz="0.002268"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.21325" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_1_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/wrist_1_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/wrist_1_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00168" ixy="0" ixz="0" iyy="0.00168" iyz="0" izz="0.0014399999999999999"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.11235 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_2_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/wrist_2_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/wrist_2_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00168" ixy="0" ixz="0" iyy="0.00168" iyz="0" izz="0.0014399999999999999"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.08535" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.15"/>
  </joint>
  <link name="wrist_3_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/wrist_3_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/wrist_3_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00022385416666666666" ixy="0" ixz="0" iyy="0.00022385416666666666" iyz="0" izz="0.000354375"/>
    </inertial>
  </link>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0.0819 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <!-- a massless frame with an explicit zero inertial -->
  <link name="ee_link">
    <visual>
      <geometry><mesh filename="package://ur3/meshes/visual/ee_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://ur3/meshes/collision/ee_link.stl"/></geometry>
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
    <origin xyz="0 0.0819 0" rpy="-1.5707963267948966 0 0"/>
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
