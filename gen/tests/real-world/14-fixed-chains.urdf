<?xml version="1.0"?>
<!-- Long fixed chains: pedestal, adapter plates, flange, tool changer, tool; a massless link between two moving joints (a virtual wrist link) -->
<!-- warns: none -->
<robot name="fixed_chain">
  <link name="world">
  </link>
  <joint name="world_to_pedestal" type="fixed">
    <parent link="world"/>
    <child link="pedestal"/>
    <origin xyz="1 0.5 0" rpy="0 0 0"/>
  </joint>
  <link name="pedestal">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/pedestal.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/pedestal.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="2" ixy="0" ixz="0" iyy="2" iyz="0" izz="0.5"/>
    </inertial>
  </link>
  <joint name="pedestal_to_plate" type="fixed">
    <parent link="pedestal"/>
    <child link="mount_plate"/>
    <origin xyz="0 0 0.8" rpy="0 0 0.7853981633974483"/>
  </joint>
  <link name="mount_plate">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/mount_plate.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/mount_plate.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="plate_to_base" type="fixed">
    <parent link="mount_plate"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
  </link>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="2"/>
    <dynamics damping="1" friction="0.5"/>
  </joint>
  <link name="l1">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/l1.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/l1.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="100" velocity="2"/>
    <dynamics damping="1" friction="0.5"/>
  </joint>
  <link name="l2">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/l2.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/l2.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.005" ixy="0.001" ixz="0" iyy="0.05" iyz="0" izz="0.05"/>
    </inertial>
  </link>
  <!-- a massless intermediate link: the next joint carries the mass -->
  <joint name="j3" type="revolute">
    <parent link="l2"/>
    <child link="l3_virtual"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" effort="60" velocity="2"/>
  </joint>
  <link name="l3_virtual">
  </link>
  <joint name="j4" type="revolute">
    <parent link="l3_virtual"/>
    <child link="l4"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="30" velocity="3"/>
  </joint>
  <link name="l4">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/l4.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/l4.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <joint name="l4_to_flange" type="fixed">
    <parent link="l4"/>
    <child link="flange"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
  <link name="flange">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/flange.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/flange.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="flange_to_changer" type="fixed">
    <parent link="flange"/>
    <child link="tool_changer"/>
    <origin xyz="0 0 0.01" rpy="0 0 0.3"/>
  </joint>
  <link name="tool_changer">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/tool_changer.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/tool_changer.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="changer_to_tool" type="fixed">
    <parent link="tool_changer"/>
    <child link="tool"/>
    <origin xyz="0 0 0.04" rpy="0.1 -0.2 0"/>
  </joint>
  <link name="tool">
    <visual>
      <geometry><mesh filename="package://fixed_chain/meshes/visual/tool.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://fixed_chain/meshes/collision/tool.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.02 0 0.08" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="-0.0002" iyy="0.0025" iyz="0.0001" izz="0.001"/>
    </inertial>
  </link>
  <joint name="tool_to_tcp" type="fixed">
    <parent link="tool"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.16" rpy="0 0 0"/>
  </joint>
  <link name="tcp">
  </link>
</robot>
