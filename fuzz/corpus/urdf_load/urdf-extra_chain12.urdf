<?xml version="1.0"?>
<!-- A 12-joint serial chain with random joint axes (aligned, negative and unaligned),
     random origins and rotated inertial frames, for the Pinocchio comparison tests. -->
<robot name="chain12">
  <link name="l0"/>
  <joint name="joint1" type="revolute">
    <parent link="l0"/>
    <child link="l1"/>
    <origin xyz="-0.0352 -0.0698 0.1476" rpy="-0.8551 0.0718 -0.2686"/>
    <axis xyz="0 0 1"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="-0.043 -0.0409 0.0425" rpy="0.9806 -1.1286 -0.8303"/>
      <mass value="1.254"/>
      <inertia ixx="0.001395" ixy="0" ixz="0" iyy="0.002519" iyz="0" izz="0.001459"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.0255 0.0895 0.1366" rpy="-0.2066 0.9525 -0.9068"/>
    <axis xyz="0 1 0"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="-0.0192 0.0316 0.0181" rpy="0.2448 0.4167 -0.3828"/>
      <mass value="0.5591"/>
      <inertia ixx="0.00317" ixy="0" ixz="0" iyy="0.001842" iyz="0" izz="0.002025"/>
    </inertial>
  </link>
  <joint name="joint3" type="prismatic">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.0095 -0.0874 0.0589" rpy="-0.5881 0.3608 -0.1448"/>
    <axis xyz="1 0 0"/>
    <limit effort="50" lower="-0.2" upper="0.2" velocity="1"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="0.0294 0.0199 0.0244" rpy="0.2233 0.0756 1.1254"/>
      <mass value="0.9595"/>
      <inertia ixx="0.001764" ixy="0" ixz="0" iyy="0.002352" iyz="0" izz="0.002207"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.0459 -0.0424 0.197" rpy="-0.7639 -0.1638 0.5143"/>
    <axis xyz="0 0 -1"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l4">
    <inertial>
      <origin xyz="0.0265 0.0073 0.0875" rpy="-0.5588 0.5859 0.2831"/>
      <mass value="1.7701"/>
      <inertia ixx="0.001304" ixy="0" ixz="0" iyy="0.001978" iyz="0" izz="0.000961"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.016 -0.0088 0.176" rpy="0.8894 -0.0518 0.3283"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l5">
    <inertial>
      <origin xyz="0.0322 -0.0215 0.0386" rpy="0.506 -1.4323 -0.1149"/>
      <mass value="2.4848"/>
      <inertia ixx="0.001028" ixy="0" ixz="0" iyy="0.002203" iyz="0" izz="0.002451"/>
    </inertial>
  </link>
  <joint name="joint6" type="continuous">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="-0.0664 -0.0766 0.0588" rpy="0.5365 -0.7413 -0.5048"/>
    <axis xyz="-0.36 0.8 0.48"/>
    <limit effort="50" velocity="3"/>
  </joint>
  <link name="l6">
    <inertial>
      <origin xyz="0.0049 0.0383 0.0819" rpy="1.092 -0.6647 -0.2541"/>
      <mass value="1.2882"/>
      <inertia ixx="0.001485" ixy="0" ixz="0" iyy="0.002286" iyz="0" izz="0.00118"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="-0.0282 0.0768 0.1937" rpy="-0.6982 -0.6476 -0.5361"/>
    <axis xyz="0 -1 0"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l7">
    <inertial>
      <origin xyz="-0.0496 -0.0081 0.0369" rpy="0.199 1.3593 0.5715"/>
      <mass value="0.878"/>
      <inertia ixx="0.0011" ixy="0" ixz="0" iyy="0.001478" iyz="0" izz="0.001647"/>
    </inertial>
  </link>
  <joint name="joint8" type="prismatic">
    <parent link="l7"/>
    <child link="l8"/>
    <origin xyz="0.0031 0.0235 0.1514" rpy="-0.892 0.7991 0.5599"/>
    <axis xyz="0.8 0 0.6"/>
    <limit effort="50" lower="-0.2" upper="0.2" velocity="1"/>
  </joint>
  <link name="l8">
    <inertial>
      <origin xyz="-0.0396 0.0134 0.0062" rpy="-1.298 -0.8737 -1.0131"/>
      <mass value="1.1778"/>
      <inertia ixx="0.001833" ixy="0" ixz="0" iyy="0.001731" iyz="0" izz="0.001489"/>
    </inertial>
  </link>
  <joint name="joint9" type="revolute">
    <parent link="l8"/>
    <child link="l9"/>
    <origin xyz="-0.032 -0.0895 0.05" rpy="-0.6975 -0.7971 -0.2728"/>
    <axis xyz="0.267261 0.534522 0.801784"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l9">
    <inertial>
      <origin xyz="-0.0248 -0.0153 0.0364" rpy="-1.1315 1.0468 1.4793"/>
      <mass value="0.6268"/>
      <inertia ixx="0.000613" ixy="0" ixz="0" iyy="0.001603" iyz="0" izz="0.001717"/>
    </inertial>
  </link>
  <joint name="joint10" type="revolute">
    <parent link="l9"/>
    <child link="l10"/>
    <origin xyz="-0.0068 -0.0032 0.0629" rpy="-0.7956 -0.3147 -0.4705"/>
    <axis xyz="1 0 0"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l10">
    <inertial>
      <origin xyz="0.0028 -0.0353 0.0543" rpy="-1.4189 0.0843 1.4355"/>
      <mass value="2.3922"/>
      <inertia ixx="0.001329" ixy="0" ixz="0" iyy="0.000661" iyz="0" izz="0.000793"/>
    </inertial>
  </link>
  <joint name="joint11" type="revolute">
    <parent link="l10"/>
    <child link="l11"/>
    <origin xyz="0.0727 0.0392 0.0892" rpy="-0.2666 -0.6659 0.5439"/>
    <axis xyz="0 0 1"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l11">
    <inertial>
      <origin xyz="0.0312 0.0485 0.0853" rpy="0.9182 0.955 0.7196"/>
      <mass value="0.7907"/>
      <inertia ixx="0.00086" ixy="0" ixz="0" iyy="0.001066" iyz="0" izz="0.000801"/>
    </inertial>
  </link>
  <joint name="joint12" type="revolute">
    <parent link="l11"/>
    <child link="l12"/>
    <origin xyz="-0.0547 0.0035 0.1033" rpy="-0.942 -0.9441 -0.4412"/>
    <axis xyz="0.6 -0.8 0"/>
    <limit effort="50" lower="-2.8" upper="2.8" velocity="3"/>
  </joint>
  <link name="l12">
    <inertial>
      <origin xyz="0.0437 0.0488 0.0955" rpy="-0.4061 -0.8386 -0.8195"/>
      <mass value="1.2839"/>
      <inertia ixx="0.000506" ixy="0" ixz="0" iyy="0.000795" iyz="0" izz="0.001196"/>
    </inertial>
  </link>
</robot>
