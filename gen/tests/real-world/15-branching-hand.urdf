<?xml version="1.0"?>
<!-- A 2-DOF wrist carrying a three-finger hand: three branches of two joints each, fingertip frames without inertial, a palm inertia violating the triangle inequality -->
<!-- warns: the inertia of link `palm` violates the triangle inequality @ 58 -->
<robot name="three_finger_hand">
  <link name="forearm">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/forearm.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/forearm.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="wrist_pitch" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="3"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="wrist">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/wrist.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/wrist.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="5e-05" ixy="0" ixz="0" iyy="5e-05" iyz="0" izz="3e-05"/>
    </inertial>
  </link>
  <joint name="wrist_roll" type="continuous">
    <parent link="wrist"/>
    <child link="palm"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="3"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <!-- a flat palm: Izz exceeds Ixx + Iyy (a CAD-export error) -->
  <link name="palm">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/palm.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/palm.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="finger1_base" type="revolute">
    <parent link="palm"/>
    <child link="finger1_prox"/>
    <origin xyz="0.035 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="1" velocity="2"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="finger1_prox">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/finger1_prox.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/finger1_prox.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="6e-07"/>
    </inertial>
  </link>
  <joint name="finger1_mid" type="revolute">
    <parent link="finger1_prox"/>
    <child link="finger1_dist"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.6" effort="1" velocity="2"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="finger1_dist">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/finger1_dist.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/finger1_dist.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="3e-07"/>
    </inertial>
  </link>
  <joint name="finger1_tip_joint" type="fixed">
    <parent link="finger1_dist"/>
    <child link="finger1_tip"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="finger1_tip">
  </link>
  <joint name="finger2_base" type="revolute">
    <parent link="palm"/>
    <child link="finger2_prox"/>
    <origin xyz="-0.017499999999999995 0.030310889132455356 0.08" rpy="0 0 2.0943951023931953"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="1" velocity="2"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="finger2_prox">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/finger2_prox.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/finger2_prox.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="6e-07"/>
    </inertial>
  </link>
  <joint name="finger2_mid" type="revolute">
    <parent link="finger2_prox"/>
    <child link="finger2_dist"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.6" effort="1" velocity="2"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="finger2_dist">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/finger2_dist.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/finger2_dist.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="3e-07"/>
    </inertial>
  </link>
  <joint name="finger2_tip_joint" type="fixed">
    <parent link="finger2_dist"/>
    <child link="finger2_tip"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="finger2_tip">
  </link>
  <joint name="finger3_base" type="revolute">
    <parent link="palm"/>
    <child link="finger3_prox"/>
    <origin xyz="-0.017499999999999995 -0.030310889132455356 0.08" rpy="0 0 -2.0943951023931953"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.4" effort="1" velocity="2"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="finger3_prox">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/finger3_prox.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/finger3_prox.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4e-06" ixy="0" ixz="0" iyy="4e-06" iyz="0" izz="6e-07"/>
    </inertial>
  </link>
  <joint name="finger3_mid" type="revolute">
    <parent link="finger3_prox"/>
    <child link="finger3_dist"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="1.6" effort="1" velocity="2"/>
    <dynamics damping="0.01" friction="0"/>
  </joint>
  <link name="finger3_dist">
    <visual>
      <geometry><mesh filename="package://three_finger_hand/meshes/visual/finger3_dist.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://three_finger_hand/meshes/collision/finger3_dist.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="3e-07"/>
    </inertial>
  </link>
  <joint name="finger3_tip_joint" type="fixed">
    <parent link="finger3_dist"/>
    <child link="finger3_tip"/>
    <origin xyz="0 0 0.03" rpy="0 0 0"/>
  </joint>
  <link name="finger3_tip">
  </link>
</robot>
