<?xml version="1.0"?>
<!-- The smallest floating-base description: a world link, a floating joint, a one-joint pendulum -->
<!-- warns: joint `free` is `floating` from the root link @ 20 -->
<robot name="floating_world">
  <link name="world">
  </link>
  <link name="body">
    <visual>
      <geometry><mesh filename="package://floating_world/meshes/visual/body.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://floating_world/meshes/collision/body.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="free" type="floating">
    <parent link="world"/>
    <child link="body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
  <joint name="hinge" type="revolute">
    <parent link="body"/>
    <child link="pendulum"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="5" velocity="2"/>
  </joint>
  <link name="pendulum">
    <visual>
      <geometry><mesh filename="package://floating_world/meshes/visual/pendulum.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://floating_world/meshes/collision/pendulum.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
</robot>
