<?xml version="1.0"?>
<!-- A dual-arm torso (Baxter-like): a torso fixed to the world, two 3-DOF arms branching from it, massless gripper frames, a head pan joint -->
<!-- warns: none -->
<robot name="dual_arm">
  <link name="world">
  </link>
  <joint name="world_to_torso" type="fixed">
    <parent link="world"/>
    <child link="torso"/>
    <origin xyz="0 0 0.9" rpy="0 0 0"/>
  </joint>
  <link name="torso">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/torso.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/torso.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="35"/>
      <inertia ixx="1.5" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="0.5"/>
    </inertial>
  </link>
  <joint name="head_pan" type="revolute">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0.06 0 0.7" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4" upper="1.4" effort="5" velocity="1.5"/>
  </joint>
  <link name="head">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/head.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/head.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.55"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <joint name="head_camera" type="fixed">
    <parent link="head"/>
    <child link="head_camera_frame"/>
    <origin xyz="0.12 0 0.06" rpy="0 0 0"/>
  </joint>
  <link name="head_camera_frame">
  </link>
  <joint name="left_s0" type="revolute">
    <parent link="torso"/>
    <child link="left_upper_shoulder"/>
    <origin xyz="0.064 0.26 0.13" rpy="0 0 0.7853981633974483"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7" upper="1.7" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <link name="left_upper_shoulder">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/left_upper_shoulder.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/left_upper_shoulder.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.018 0.001 0.11" rpy="0 0 0"/>
      <mass value="5.7"/>
      <inertia ixx="0.047" ixy="-0.0006" ixz="0.00012" iyy="0.038" iyz="-0.00021" izz="0.036"/>
    </inertial>
  </link>
  <joint name="left_s1" type="revolute">
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <origin xyz="0.069 0 0.27" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.1" upper="1" effort="50" velocity="1.5"/>
    <dynamics damping="1.2" friction="0"/>
  </joint>
  <link name="left_lower_shoulder">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/left_lower_shoulder.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/left_lower_shoulder.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.007 -0.117 0.0019" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.027" ixy="-0.0029" ixz="-1.9e-05" iyy="0.011" iyz="9e-05" izz="0.024"/>
    </inertial>
  </link>
  <joint name="left_e0" type="revolute">
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="50" velocity="1.5"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="left_upper_elbow">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/left_upper_elbow.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/left_upper_elbow.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.005 0.0018 0.18" rpy="0 0 0"/>
      <mass value="4.3"/>
      <inertia ixx="0.028" ixy="0.00015" ixz="-0.00073" iyy="0.028" iyz="0.00024" izz="0.0068"/>
    </inertial>
  </link>
  <joint name="left_hand" type="fixed">
    <parent link="left_upper_elbow"/>
    <child link="left_gripper_base"/>
    <origin xyz="0 0 0.37" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper_base">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/left_gripper_base.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/left_gripper_base.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="left_endpoint" type="fixed">
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper">
  </link>
  <joint name="right_s0" type="revolute">
    <parent link="torso"/>
    <child link="right_upper_shoulder"/>
    <origin xyz="0.064 -0.26 0.13" rpy="0 0 -0.7853981633974483"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7" upper="1.7" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <link name="right_upper_shoulder">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/right_upper_shoulder.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/right_upper_shoulder.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.018 0.001 0.11" rpy="0 0 0"/>
      <mass value="5.7"/>
      <inertia ixx="0.047" ixy="-0.0006" ixz="0.00012" iyy="0.038" iyz="-0.00021" izz="0.036"/>
    </inertial>
  </link>
  <joint name="right_s1" type="revolute">
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <origin xyz="0.069 0 0.27" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.1" upper="1" effort="50" velocity="1.5"/>
    <dynamics damping="1.2" friction="0"/>
  </joint>
  <link name="right_lower_shoulder">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/right_lower_shoulder.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/right_lower_shoulder.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.007 -0.117 0.0019" rpy="0 0 0"/>
      <mass value="3.2"/>
      <inertia ixx="0.027" ixy="-0.0029" ixz="-1.9e-05" iyy="0.011" iyz="9e-05" izz="0.024"/>
    </inertial>
  </link>
  <joint name="right_e0" type="revolute">
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <origin xyz="0.102 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="50" velocity="1.5"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="right_upper_elbow">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/right_upper_elbow.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/right_upper_elbow.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.005 0.0018 0.18" rpy="0 0 0"/>
      <mass value="4.3"/>
      <inertia ixx="0.028" ixy="0.00015" ixz="-0.00073" iyy="0.028" iyz="0.00024" izz="0.0068"/>
    </inertial>
  </link>
  <joint name="right_hand" type="fixed">
    <parent link="right_upper_elbow"/>
    <child link="right_gripper_base"/>
    <origin xyz="0 0 0.37" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper_base">
    <visual>
      <geometry><mesh filename="package://dual_arm/meshes/visual/right_gripper_base.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://dual_arm/meshes/collision/right_gripper_base.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <joint name="right_endpoint" type="fixed">
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper">
  </link>
</robot>
