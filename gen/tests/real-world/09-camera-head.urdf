<?xml version="1.0"?>
<!-- A pan-tilt camera head: camera, optical and IMU frames (massless), a camera inertia that violates the triangle inequality, a sensor mount with a −1e-22 principal moment -->
<!-- warns: the inertia of link `camera_mount` has a negative principal moment @ 77 -->
<!-- warns: the inertia of link `imu_link` violates the triangle inequality @ 129 -->
<robot name="pan_tilt_camera">
  <link name="base_link">
    <visual>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/visual/base_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/collision/base_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="pan_link"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.7" upper="2.7" effort="5" velocity="3"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <link name="pan_link">
    <visual>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/visual/pan_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/collision/pan_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="tilt_joint" type="revolute">
    <parent link="pan_link"/>
    <child link="tilt_link"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="5" velocity="3"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <link name="tilt_link">
    <visual>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/visual/tilt_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/collision/tilt_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="camera_mount_joint" type="fixed">
    <parent link="tilt_link"/>
    <child link="camera_mount"/>
    <origin xyz="0.02 0 0.01" rpy="0 0 0"/>
  </joint>
  <!-- a mount plate (a thin disc) whose smallest principal moment rounds to −1e-22 -->
  <link name="camera_mount">
    <visual>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/visual/camera_mount.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/collision/camera_mount.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="-1e-22"/>
    </inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="camera_mount"/>
    <child link="camera_link"/>
    <origin xyz="0.03 0 0.02" rpy="0 0 0"/>
  </joint>
  <!-- a depth camera as shipped (a consistent box inertia) -->
  <link name="camera_link">
    <visual>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/visual/camera_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/collision/camera_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.072"/>
      <inertia ixx="0.003881243" ixy="0" ixz="0" iyy="0.00049894" iyz="0" izz="0.003879257"/>
    </inertial>
  </link>
  <joint name="camera_depth_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_depth_frame"/>
    <origin xyz="0 0.0175 0" rpy="0 0 0"/>
  </joint>
  <link name="camera_depth_frame">
  </link>
  <joint name="camera_depth_optical_joint" type="fixed">
    <parent link="camera_depth_frame"/>
    <child link="camera_depth_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
  <link name="camera_depth_optical_frame">
  </link>
  <joint name="imu_joint" type="fixed">
    <parent link="tilt_link"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0.005" rpy="0 0 0"/>
  </joint>
  <!-- an IMU board with a box inertia that violates the triangle inequality -->
  <link name="imu_link">
    <visual>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/visual/imu_link.dae"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://pan_tilt_camera/meshes/collision/imu_link.stl"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
</robot>
