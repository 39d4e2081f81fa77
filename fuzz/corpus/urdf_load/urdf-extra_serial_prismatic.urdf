<?xml version="1.0"?>
<!-- A serial chain mixing revolute and prismatic joints: an unaligned prismatic axis, a
     prismatic axis along -z, an unaligned revolute axis, rotated <inertial> frames, a fixed
     joint with mass in the middle of the chain and a massless link between moving joints.
     Used by the Pinocchio comparison tests. -->
<robot name="serial_prismatic">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="10"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <joint name="j1_pitch" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150" lower="-2" upper="2" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.05 0 0.15" rpy="0.3 -0.2 0.1"/>
      <mass value="2.5"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0.002" iyy="0.035" iyz="-0.001" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j2_slide" type="prismatic">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.02 0.3" rpy="0.1 0.4 -0.2"/>
    <axis xyz="0.2 -0.4 0.9"/>
    <limit effort="300" lower="-0.1" upper="0.25" velocity="0.4"/>
    <dynamics damping="5" friction="2"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.02 0.01 0.08" rpy="-0.6 0.5 1.0"/>
      <mass value="1.7"/>
      <inertia ixx="0.012" ixy="-0.0005" ixz="0.0007" iyy="0.009" iyz="0.0004" izz="0.006"/>
    </inertial>
  </link>
  <joint name="link2_to_link3" type="fixed">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.01 0 0.2" rpy="0.5 -0.3 0.2"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.03 0.05" rpy="0.2 0.2 -0.4"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.0025" iyz="0.0002" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="j3_twist" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.1" rpy="-0.2 0 0.3"/>
    <axis xyz="0.6 0.3 0.74"/>
    <limit effort="40" lower="-3" upper="3" velocity="3"/>
  </joint>
  <link name="link4"/>
  <joint name="j4_drop" type="prismatic">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.05 0 0.05" rpy="0 0.5 0"/>
    <axis xyz="0 0 -1"/>
    <limit effort="100" lower="0" upper="0.15" velocity="0.3"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.03 -0.02 -0.04" rpy="0.9 0.1 -0.3"/>
      <mass value="0.6"/>
      <inertia ixx="0.0009" ixy="0.00005" ixz="-0.00003" iyy="0.0011" iyz="0.00002" izz="0.0007"/>
    </inertial>
  </link>
  <joint name="j5_roll" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 -0.08" rpy="0.3 0.3 0.3"/>
    <axis xyz="-1 0 0"/>
    <limit effort="10" lower="-3" upper="3" velocity="4"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0.2"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
</robot>
