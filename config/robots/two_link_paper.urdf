<?xml version="1.0"?>
<!-- The two-link arm of the paper §5.1 (adaptarm::plant::TwoLinkPaperArm as a URDF).
     Point masses m1 = 3 kg, m2 = 2 kg at the link tips, l1 = 0.8 m, l2 = 1 m. The arm moves in
     the vertical x-z plane of base_link (gravity along -z): both joints turn about -y, so
     q1 = 0 points link 1 along +x (horizontal) and q1 > 0 raises it. Load with gravity
     (0, 0, -10) to match the paper's g = 10. The 1e-12 kg·m² inertias stand for point masses
     (they change M by ~1e-12, far below the 1e-9 agreement the tests ask for). -->
<robot name="two_link_paper">
  <link name="base_link"/>

  <joint name="shoulder" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.8 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>

  <joint name="elbow" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="1.0 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>

  <!-- The distal end of link 2, where a payload on link 2 sits. -->
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip"/>
</robot>
