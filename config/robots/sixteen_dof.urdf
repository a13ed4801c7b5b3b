<?xml version="1.0"?>
<!-- A 16-joint serial arm for scale benchmarks (SPEC §10: lockstep rate of a 16-joint arm, the
     bound of the topic types). Not a real robot: 16 revolute joints alternating yaw/pitch, 0.1 m
     apart, masses from 2.0 kg at the base to 0.2 kg at the tip, solid-cylinder inertias.
     Chain: base_link -> link1 .. link16 -> flange. -->
<robot name="sixteen_dof">
  <link name="base_link"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="300" velocity="3.0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.000"/>
      <inertia ixx="0.002467" ixy="0" ixz="0" iyy="0.002467" iyz="0" izz="0.001600"/>
    </inertial>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="281" velocity="3.0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.880"/>
      <inertia ixx="0.002319" ixy="0" ixz="0" iyy="0.002319" iyz="0" izz="0.001504"/>
    </inertial>
  </link>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="262" velocity="3.0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.760"/>
      <inertia ixx="0.002171" ixy="0" ixz="0" iyy="0.002171" iyz="0" izz="0.001408"/>
    </inertial>
  </link>

  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="244" velocity="3.0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.640"/>
      <inertia ixx="0.002023" ixy="0" ixz="0" iyy="0.002023" iyz="0" izz="0.001312"/>
    </inertial>
  </link>

  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="225" velocity="3.0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.520"/>
      <inertia ixx="0.001875" ixy="0" ixz="0" iyy="0.001875" iyz="0" izz="0.001216"/>
    </inertial>
  </link>

  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="206" velocity="3.0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.400"/>
      <inertia ixx="0.001727" ixy="0" ixz="0" iyy="0.001727" iyz="0" izz="0.001120"/>
    </inertial>
  </link>

  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="188" velocity="3.0"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.280"/>
      <inertia ixx="0.001579" ixy="0" ixz="0" iyy="0.001579" iyz="0" izz="0.001024"/>
    </inertial>
  </link>

  <joint name="joint8" type="revolute">
    <parent link="link7"/>
    <child link="link8"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="169" velocity="3.0"/>
  </joint>
  <link name="link8">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.160"/>
      <inertia ixx="0.001431" ixy="0" ixz="0" iyy="0.001431" iyz="0" izz="0.000928"/>
    </inertial>
  </link>

  <joint name="joint9" type="revolute">
    <parent link="link8"/>
    <child link="link9"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="150" velocity="3.0"/>
  </joint>
  <link name="link9">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.040"/>
      <inertia ixx="0.001283" ixy="0" ixz="0" iyy="0.001283" iyz="0" izz="0.000832"/>
    </inertial>
  </link>

  <joint name="joint10" type="revolute">
    <parent link="link9"/>
    <child link="link10"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="131" velocity="3.0"/>
  </joint>
  <link name="link10">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.920"/>
      <inertia ixx="0.001135" ixy="0" ixz="0" iyy="0.001135" iyz="0" izz="0.000736"/>
    </inertial>
  </link>

  <joint name="joint11" type="revolute">
    <parent link="link10"/>
    <child link="link11"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="112" velocity="3.0"/>
  </joint>
  <link name="link11">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.800"/>
      <inertia ixx="0.000987" ixy="0" ixz="0" iyy="0.000987" iyz="0" izz="0.000640"/>
    </inertial>
  </link>

  <joint name="joint12" type="revolute">
    <parent link="link11"/>
    <child link="link12"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="94" velocity="3.0"/>
  </joint>
  <link name="link12">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.680"/>
      <inertia ixx="0.000839" ixy="0" ixz="0" iyy="0.000839" iyz="0" izz="0.000544"/>
    </inertial>
  </link>

  <joint name="joint13" type="revolute">
    <parent link="link12"/>
    <child link="link13"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="75" velocity="3.0"/>
  </joint>
  <link name="link13">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.560"/>
      <inertia ixx="0.000691" ixy="0" ixz="0" iyy="0.000691" iyz="0" izz="0.000448"/>
    </inertial>
  </link>

  <joint name="joint14" type="revolute">
    <parent link="link13"/>
    <child link="link14"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="56" velocity="3.0"/>
  </joint>
  <link name="link14">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.440"/>
      <inertia ixx="0.000543" ixy="0" ixz="0" iyy="0.000543" iyz="0" izz="0.000352"/>
    </inertial>
  </link>

  <joint name="joint15" type="revolute">
    <parent link="link14"/>
    <child link="link15"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="38" velocity="3.0"/>
  </joint>
  <link name="link15">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.320"/>
      <inertia ixx="0.000395" ixy="0" ixz="0" iyy="0.000395" iyz="0" izz="0.000256"/>
    </inertial>
  </link>

  <joint name="joint16" type="revolute">
    <parent link="link15"/>
    <child link="link16"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.9" upper="2.9" effort="20" velocity="3.0"/>
  </joint>
  <link name="link16">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.200"/>
      <inertia ixx="0.000247" ixy="0" ixz="0" iyy="0.000247" iyz="0" izz="0.000160"/>
    </inertial>
  </link>

  <joint name="flange_joint" type="fixed">
    <parent link="link16"/>
    <child link="flange"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
</robot>
