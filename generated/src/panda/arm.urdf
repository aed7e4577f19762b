<?xml version="1.0" encoding="utf-8"?>
<!--
  Franka Emika Panda (7 DOF) with the Franka Hand, written for armgen from published data.

  Kinematics: Franka's modified (Craig) DH table, "Robot and interface specifications",
  https://frankaemika.github.io/docs/control_parameters.html (source/control_parameters.rst):
      joint  a (m)     d (m)   alpha (rad)
      1      0         0.333   0
      2      0         0       -pi/2
      3      0         0.316   pi/2
      4      0.0825    0       pi/2
      5      -0.0825   0.384   -pi/2
      6      0         0       pi/2
      7      0.088     0       pi/2
      flange 0         0.107   0
  Each MDH step Rx(alpha) Tx(a) Rz(q) Tz(d) is written as a URDF origin with
  xyz = (a, -d sin(alpha), d cos(alpha)) and rpy = (alpha, 0, 0), axis z, so the URDF link frames are
  the MDH frames. At q = 0 the flange is at (0.088, 0, 0.333 + 0.316 + 0.384 - 0.107 = 0.926) m with
  its z axis pointing down (checked in tests/tests/oracle_data.rs).

  Joint limits (position, velocity, effort): the "Limits for Panda" table of the same page
  (source/control-parameters-joint-panda.csv): q_max = 2.8973 1.7628 2.8973 -0.0698 2.8973 3.7525
  2.8973, q_min = -q_max except q4_min = -3.0718 and q6_min = -0.0175 rad; dq_max = 2.1750 (joints
  1-4), 2.6100 (5-7) rad/s; tau_max = 87 (1-4), 12 (5-7) N·m.

  Link inertial parameters (links 1-7): C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano,
  A. De Luca, "Dynamic identification of the Franka Emika Panda robot with retrieval of feasible
  parameters using penalty-based optimization", IEEE RA-L 4(4):4147-4154, 2019; the values are the
  retrieved feasible set p^ of Tables VIII (masses, CoMs in the link frames) and IX (inertia tensor
  about the CoM, link axes) of the paper's supplementary material (revised Oct. 15, 2019),
  github.com/marcocognetti/FrankaEmikaPandaDynModel, pdf/RA-L_2019_PandaDynIdent_SUPPLEMENTARY_MATERIAL.pdf
  (also transcribed in that repository's matlab/ConvertDynPars2VREP/DynPars2VREP.m, and adopted by
  Franka in franka_ros, franka_description/robots/common/inertial.yaml). Table VIII leaves c1z
  unidentified ("*"); it does not enter the dynamics (link 1 turns about the fixed z axis) and is 0
  here, as in DynPars2VREP.m (franka_ros uses -0.04762 instead).

  Franka Hand and fingers (fixed, merged into link 7 by armgen): mass, CoM and inertia from
  franka_ros, franka_description/robots/common/inertial.yaml (Franka's file, which says it does not
  contain official values); mounting from franka_description/robots/common/franka_robot.xacro and
  franka_hand.xacro: hand at the flange rotated by -pi/4 about z, fingers 0.0584 m above the hand
  (modelled here as fixed, i.e. closed), TCP 0.1034 m above the hand. Whether Gaz et al.'s link-7
  parameters were identified with the hand mounted could not be verified from the sources available
  here; this file follows franka_ros, which pairs them with a separate hand body.

  Not modelled: joint friction. Gaz et al. identify a sigmoidal friction model (supplementary
  Table I), which is not of armgen's viscous + Coulomb form; the <dynamics> values of franka_ros are
  simulator tuning, not measurements, and are not used.

  Uncertainty (armgen's choice, in <armgen> below): every link mass and the hand mass +-20 %
  around the values above, CoMs and CoM inertias held.

  The TCP joint is named literally "${prefix}joint_eef", an unexpanded xacro prefix as found in
  public URDFs, to exercise armgen's name handling.
-->
<robot name="panda">
  <link name="panda_link0"/>

  <link name="panda_link1">
    <inertial>
      <origin xyz="3.875e-03 2.081e-03 0" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="7.0337e-01" ixy="-1.3900e-04" ixz="6.7720e-03" iyy="7.0661e-01" iyz="1.9169e-02" izz="9.1170e-03"/>
    </inertial>
  </link>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-3.141e-03 -2.872e-02 3.495e-03" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="7.9620e-03" ixy="-3.9250e-03" ixz="1.0254e-02" iyy="2.8110e-02" iyz="7.0400e-04" izz="2.5995e-02"/>
    </inertial>
  </link>
  <link name="panda_link3">
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="3.7242e-02" ixy="-4.7610e-03" ixz="-1.1396e-02" iyy="3.6155e-02" iyz="-1.2805e-02" izz="1.0830e-02"/>
    </inertial>
  </link>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="2.5853e-02" ixy="7.7960e-03" ixz="-1.3320e-03" iyy="1.9552e-02" iyz="8.6410e-03" izz="2.8323e-02"/>
    </inertial>
  </link>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="3.5549e-02" ixy="-2.1170e-03" ixz="-4.0370e-03" iyy="2.9474e-02" iyz="2.2900e-04" izz="8.6270e-03"/>
    </inertial>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="1.9640e-03" ixy="1.0900e-04" ixz="-1.1580e-03" iyy="4.3540e-03" iyz="3.4100e-04" izz="5.4330e-03"/>
    </inertial>
  </link>
  <link name="panda_link7">
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="7.35522e-01"/>
      <inertia ixx="1.2516e-02" ixy="-4.2800e-04" ixz="-1.1960e-03" iyy="1.0027e-02" iyz="-7.4100e-04" izz="4.8150e-03"/>
    </inertial>
  </link>
  <!-- The flange frame (MDH "flange" row); massless. -->
  <link name="panda_link8"/>
  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
  </link>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
  </link>
  <link name="panda_hand_tcp"/>

  <!-- MDH row 1: alpha0 = 0, a0 = 0, d1 = 0.333 -->
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <!-- MDH row 2: alpha1 = -pi/2 -->
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.1750" effort="87"/>
  </joint>
  <!-- MDH row 3: alpha2 = pi/2, d3 = 0.316 -->
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.1750" effort="87"/>
  </joint>
  <!-- MDH row 4: alpha3 = pi/2, a3 = 0.0825 -->
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.1750" effort="87"/>
  </joint>
  <!-- MDH row 5: alpha4 = -pi/2, a4 = -0.0825, d5 = 0.384 -->
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <!-- MDH row 6: alpha5 = pi/2 -->
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.6100" effort="12"/>
  </joint>
  <!-- MDH row 7: alpha6 = pi/2, a6 = 0.088 -->
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.6100" effort="12"/>
  </joint>
  <!-- MDH flange row: d = 0.107 -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <!-- Prismatic finger joints in the real hand; frozen (closed) here. -->
  <joint name="panda_finger_joint1" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
  </joint>
  <joint name="panda_finger_joint2" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
  </joint>
  <joint name="${prefix}joint_eef" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>

  <armgen gravity="0 0 -9.81">
    <description>Franka Emika Panda with Franka Hand: Franka's MDH kinematics and limits, link inertial parameters of Gaz et al. (IEEE RA-L 2019)</description>
    <mass link="panda_link1" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_link2" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_link3" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_link4" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_link5" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_link6" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_link7" min_factor="0.8" max_factor="1.2"/>
    <mass link="panda_hand" min_factor="0.8" max_factor="1.2"/>
  </armgen>
</robot>
