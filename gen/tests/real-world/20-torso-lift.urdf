<?xml version="1.0"?>
<!-- A Fetch-like torso lift (prismatic) under a 3-DOF arm, sensor frames without inertial, a laser mount with mass 0 -->
<!-- warns: none -->
<robot name="torso_lift_arm">
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0036 0 0.0014" rpy="0 0 0"/>
      <mass value="70"/>
      <inertia ixx="1.22" ixy="0.0087" ixz="-0.011" iyy="2.07" iyz="-0.0017" izz="2.1"/>
    </inertial>
  </link>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser_link"/>
    <origin xyz="0.235 0 0.29" rpy="0 0 0"/>
  </joint>
  <link name="laser_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/laser_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/laser_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="-0.086875 0 0.37743" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.386" effort="450" velocity="0.1"/>
    <dynamics damping="100" friction="0"/>
  </joint>
  <link name="torso_lift_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/torso_lift_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/torso_lift_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.0013 -0.0009 0.2935" rpy="0 0 0"/>
      <mass value="10.78"/>
      <inertia ixx="0.33" ixy="-0.0001" ixz="0.0031" iyy="0.34" iyz="0.0015" izz="0.092"/>
    </inertial>
  </link>
  <joint name="head_camera_joint" type="fixed">
    <parent link="torso_lift_link"/>
    <child link="head_camera_link"/>
    <origin xyz="0.05 0 0.6" rpy="0 0 0"/>
  </joint>
  <link name="head_camera_link">
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="shoulder_pan_link"/>
    <origin xyz="0.119525 0 0.34858" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6056" upper="1.6056" effort="33.82" velocity="1.256"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="shoulder_pan_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/shoulder_pan_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/shoulder_pan_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.0927 -0.0056 0.0564" rpy="0 0 0"/>
      <mass value="2.5587"/>
      <inertia ixx="0.0043" ixy="-0.0001" ixz="0.001" iyy="0.0087" iyz="-0.0001" izz="0.0087"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_pan_link"/>
    <child link="shoulder_lift_link"/>
    <origin xyz="0.117 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.221" upper="1.518" effort="131.76" velocity="1.454"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="shoulder_lift_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/shoulder_lift_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/shoulder_lift_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.1432 0.0072 -0.0001" rpy="0 0 0"/>
      <mass value="2.6615"/>
      <inertia ixx="0.0028" ixy="-0.0021" ixz="0" iyy="0.0111" iyz="0" izz="0.0112"/>
    </inertial>
  </link>
  <joint name="upperarm_roll_joint" type="continuous">
    <parent link="shoulder_lift_link"/>
    <child link="upperarm_roll_link"/>
    <origin xyz="0.219 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="76.94" velocity="1.571"/>
    <dynamics damping="5" friction="0"/>
  </joint>
  <link name="upperarm_roll_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/upperarm_roll_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/upperarm_roll_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.1165 0.0014 0" rpy="0 0 0"/>
      <mass value="2.3311"/>
      <inertia ixx="0.0019" ixy="-0.0001" ixz="0" iyy="0.0045" iyz="0" izz="0.0047"/>
    </inertial>
  </link>
  <joint name="gripper_axis" type="fixed">
    <parent link="upperarm_roll_link"/>
    <child link="gripper_link"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper_link">
    <visual>
      <geometry><mesh filename="package://torso_lift_arm/meshes/visual/gripper_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://torso_lift_arm/meshes/collision/gripper_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.09 -0.0001 -0.0017" rpy="0 0 0"/>
      <mass value="1.5175"/>
      <inertia ixx="0.0013" ixy="-0" ixz="0" iyy="0.0019" iyz="-0" izz="0.0024"/>
    </inertial>
  </link>
</robot>
