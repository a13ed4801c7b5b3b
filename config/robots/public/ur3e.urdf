<?xml version="1.0"?>
<!-- Universal Robots UR3e, inertial/joint/limit data only (no meshes): UniversalRobots/Universal_Robots_ROS2_Description config/ur3e/physical_parameters.yaml (masses, centres of mass, inertia tensors and their rotations), the UR3e DH parameters of Universal Robots' "DH parameters for calculations of kinematics and dynamics" (d1 0.15185, a2 -0.24355, a3 -0.2132, d4 0.13105, d5 0.08535, d6 0.0921: the nominal default_kinematics) and config/ur3e/joint_limits.yaml (effort, velocity, position; elbow +/-pi as there), assembled as urdf/ur_macro.xacro does (as ur5e.urdf here). -->
<robot name="ur3e">
  <link name="base_link_inertia"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.15185" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="56" velocity="3.141593"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0.0 0.0 -0.02" rpy="1.570796326794897 0 0"/>
      <mass value="1.98"/>
      <inertia ixx="0.0027657" ixy="9.6e-06" ixz="-1.49e-05" iyy="0.0021501" iyz="0.0001873" izz="0.0025626"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="56" velocity="3.141593"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.11355 0.0 0.1157" rpy="0 0 0"/>
      <mass value="3.4445"/>
      <inertia ixx="0.0042623" ixy="-4.09e-05" ixz="-0.001496" iyy="0.0460284" iyz="-1.29e-05" izz="0.0448947"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.24355 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141593" upper="3.141593" effort="28" velocity="3.141593"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.1632 0.0 0.0238" rpy="0 0 0"/>
      <mass value="1.437"/>
      <inertia ixx="0.0010511" ixy="0.0" ixz="-3.31e-05" iyy="0.0113396" iyz="2.2e-06" izz="0.0110895"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.2132 0 0.13105" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="12" velocity="6.283185"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0.0 -0.01 0.0" rpy="1.570796326794897 0 0"/>
      <mass value="0.871"/>
      <inertia ixx="0.0008174" ixy="-5e-07" ixz="2.1e-06" iyy="0.0006844" iyz="6.17e-05" izz="0.0005497"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 -0.08535 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="12" velocity="6.283185"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0.0 0.01 0.0" rpy="-1.570796326794897 0 0"/>
      <mass value="0.805"/>
      <inertia ixx="0.0006059" ixy="-6e-07" ixz="-6e-07" iyy="0.0005837" iyz="-2.71e-05" izz="0.0003831"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0.0921 0" rpy="1.570796326794897 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185" upper="6.283185" effort="12" velocity="6.283185"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0.0 0.0 -0.02" rpy="0 0 0"/>
      <mass value="0.261"/>
      <inertia ixx="0.000108" ixy="-1e-07" ixz="-1e-07" iyy="0.0001086" iyz="-2e-07" izz="0.0001371"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
