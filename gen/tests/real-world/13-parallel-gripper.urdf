<?xml version="1.0"?>
<!-- A 4-DOF arm with a parallel gripper: the driven finger locked as fixed, the mimic finger locked too, massless grasp frames -->
<!-- warns: none -->
<robot name="arm_with_gripper">
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.006"/>
    </inertial>
  </link>
  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="20" velocity="3"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="shoulder">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/shoulder.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/shoulder.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <joint name="shoulder_joint" type="revolute">
    <parent link="shoulder"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.9" upper="1.9" effort="20" velocity="3"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="upper_arm">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/upper_arm.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/upper_arm.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.1" upper="1.6" effort="15" velocity="3"/>
    <dynamics damping="0.1" friction="0.2"/>
  </joint>
  <link name="forearm">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/forearm.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/forearm.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="wrist_angle" type="revolute">
    <parent link="forearm"/>
    <child link="gripper_link"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="2.1" effort="5" velocity="3"/>
  </joint>
  <link name="gripper_link">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/gripper_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/gripper_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.00012" iyz="0" izz="0.00012"/>
    </inertial>
  </link>
  <joint name="ee_gripper" type="fixed">
    <parent link="gripper_link"/>
    <child link="ee_gripper_link"/>
    <origin xyz="0.06 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee_gripper_link">
  </link>
  <!-- prismatic (0.015 to 0.037 m) in the vendor file: locked at 0.03 m -->
  <joint name="left_finger" type="fixed">
    <parent link="ee_gripper_link"/>
    <child link="left_finger_link"/>
    <origin xyz="0.02 0.03 0" rpy="0 0 0"/>
  </joint>
  <link name="left_finger_link">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/left_finger_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/left_finger_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.013 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="3e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <!-- the mimic finger: locked at the same opening -->
  <joint name="right_finger" type="fixed">
    <parent link="ee_gripper_link"/>
    <child link="right_finger_link"/>
    <origin xyz="0.02 -0.03 0" rpy="3.141592653589793 0 0"/>
    <mimic joint="left_finger" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger_link">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/right_finger_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/right_finger_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.013 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="3e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <joint name="ee_arm" type="fixed">
    <parent link="gripper_link"/>
    <child link="ee_arm_link"/>
    <origin xyz="0.043 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee_arm_link">
    <visual>
      <geometry><mesh filename="package://arm_with_gripper/meshes/visual/ee_arm_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://arm_with_gripper/meshes/collision/ee_arm_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
