<?xml version="1.0"?>
<!-- Idealised bodies as some descriptions write them: a thin rod (one zero principal moment), a point mass (zero inertia), a rod rotated out of its principal axes -->
<!-- warns: none -->
<robot name="rods_and_points">
  <link name="base">
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="rod"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <!-- a thin rod along x: Ixx = 0 -->
  <link name="rod">
    <visual>
      <geometry><mesh filename="package://rods_and_points/meshes/visual/rod.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://rods_and_points/meshes/collision/rod.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.020833333333333332" iyz="0" izz="0.020833333333333332"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="rod"/>
    <child link="bob"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <!-- a point mass away from the joint axis -->
  <link name="bob">
    <visual>
      <geometry><mesh filename="package://rods_and_points/meshes/visual/bob.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://rods_and_points/meshes/collision/bob.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="bob"/>
    <child link="tilted_rod"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <!-- a thin rod whose inertial frame is rotated -->
  <link name="tilted_rod">
    <visual>
      <geometry><mesh filename="package://rods_and_points/meshes/visual/tilted_rod.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://rods_and_points/meshes/collision/tilted_rod.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0.1 0" rpy="0.3 0.2 0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
