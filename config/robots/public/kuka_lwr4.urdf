<?xml version="1.0"?>
<!-- KUKA LWR 4+, inertial/joint/limit data only (no meshes): kuka-isir/rtt_lwr lwr_description/robots/kuka_lwr.urdf (identified inertials, the file's limits). -->
<robot name="kuka_lwr4">
  <link name="lwr_0_link"/>
  <joint name="lwr_0_joint" type="revolute">
    <parent link="lwr_0_link"/>
    <child link="lwr_1_link"/>
    <origin xyz="0 0 0.103" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="200" velocity="1.96349540849"/>
  </joint>
  <link name="lwr_1_link">
    <inertial>
      <origin xyz="2.1826998880744087e-05 -0.021623840412335664 -0.07915171924289198" rpy="0.239538165056 0.00537995201801 0.0492155584082"/>
      <mass value="2.0"/>
      <inertia ixx="0.0129545076394" ixy="0" ixz="0" iyy="0.0128178432409" iyz="0" izz="0.00442072765916"/>
    </inertial>
  </link>
  <joint name="lwr_1_joint" type="revolute">
    <parent link="lwr_1_link"/>
    <child link="lwr_2_link"/>
    <origin xyz="0 0 0.2105" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="200" velocity="1.96349540849"/>
  </joint>
  <link name="lwr_2_link">
    <inertial>
      <origin xyz="-0.0010097053542516513 0.028478464648332931 0.082033627936009448" rpy="0.252444092172 -0.0167820344187 0.0575928285281"/>
      <mass value="2.0"/>
      <inertia ixx="0.0132950018592" ixy="0" ixz="0" iyy="0.0131003199685" iyz="0" izz="0.0044657387969"/>
    </inertial>
  </link>
  <joint name="lwr_2_joint" type="revolute">
    <parent link="lwr_2_link"/>
    <child link="lwr_3_link"/>
    <origin xyz="0 0 0.192" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="100" velocity="1.96349540849"/>
  </joint>
  <link name="lwr_3_link">
    <inertial>
      <origin xyz="-0.00068512472584392442 0.022787627643261723 -0.078806475454300237" rpy="-0.211279484805 -0.0186487662306 -0.00721347462905"/>
      <mass value="2.0"/>
      <inertia ixx="0.0127763513867" ixy="0" ixz="0" iyy="0.0128011372133" iyz="0" izz="0.0043627376553"/>
    </inertial>
  </link>
  <joint name="lwr_3_joint" type="revolute">
    <parent link="lwr_3_link"/>
    <child link="lwr_4_link"/>
    <origin xyz="0 0.003 0.21" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="100" velocity="1.96349540849"/>
  </joint>
  <link name="lwr_4_link">
    <inertial>
      <origin xyz="-0.00025120620404353643 0.027040543208881447 0.082599870266635594" rpy="0.259090664398 -0.00225330262131 0.0469419954367"/>
      <mass value="2.0"/>
      <inertia ixx="0.0132276730313" ixy="0" ixz="0" iyy="0.0130734228464" iyz="0" izz="0.00439977729281"/>
    </inertial>
  </link>
  <joint name="lwr_4_joint" type="revolute">
    <parent link="lwr_4_link"/>
    <child link="lwr_5_link"/>
    <origin xyz="0 0 0.193" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="100" velocity="3.14159265359"/>
  </joint>
  <link name="lwr_5_link">
    <inertial>
      <origin xyz="-7.2951660343995983e-05 0.034300558520003806 -0.082836449419419589" rpy="-0.399346437469 -0.0238815557936 0.011018430381"/>
      <mass value="2.0"/>
      <inertia ixx="0.0124407882151" ixy="0" ixz="0" iyy="0.0124710412724" iyz="0" izz="0.00438005667842"/>
    </inertial>
  </link>
  <joint name="lwr_5_joint" type="revolute">
    <parent link="lwr_5_link"/>
    <child link="lwr_6_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.09439510239" upper="2.09439510239" effort="30" velocity="1.96349540849"/>
  </joint>
  <link name="lwr_6_link">
    <inertial>
      <origin xyz="0.0033265785100209406 -0.00025060639771109469 0.0006250581115164501" rpy="0.0273247151986 -0.416007068876 -0.06463859276"/>
      <mass value="2.0"/>
      <inertia ixx="0.00284169077177" ixy="0" ixz="0" iyy="0.00298256896714" iyz="0" izz="0.00296892557443"/>
    </inertial>
  </link>
  <joint name="lwr_6_joint" type="revolute">
    <parent link="lwr_6_link"/>
    <child link="lwr_7_link"/>
    <origin xyz="0 0 0.079" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839" upper="2.96705972839" effort="30" velocity="1.96349540849"/>
  </joint>
  <link name="lwr_7_link">
    <inertial>
      <origin xyz="-1.0508863000830793e-05 0.00049391465901896074 0.062507829615577853" rpy="-0.00140457256351 -0.0113238487485 -0.621939623896"/>
      <mass value="0.35"/>
      <inertia ixx="0.000581502716972" ixy="0" ixz="0" iyy="0.000584472283068" iyz="0" izz="0.000968983240391"/>
    </inertial>
  </link>
  <joint name="lwr_tool_joint" type="fixed">
    <parent link="lwr_7_link"/>
    <child link="lwr_tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="lwr_tool"/>
</robot>
