<?xml version="1.0"?>
<!-- A branched tree exercising the URDF model: a fixed chain at the root (merged into the
     fixed base), rotated <inertial> frames, unaligned revolute and prismatic axes, a negative
     continuous axis, fixed joints with mass mid-chain and at a leaf, and joints whose document
     order differs from their alphabetical order (b_left_shoulder comes before a_right_slide).
     Used by the Pinocchio comparison tests. -->
<robot name="branched_mixed">
  <link name="world"/>
  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 -0.3"/>
  </joint>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0.3 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="z_yaw" type="revolute">
    <parent link="base"/>
    <child link="torso"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" lower="-2.5" upper="2.5" velocity="3"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="torso">
    <inertial>
      <origin xyz="0.02 -0.01 0.15" rpy="0.2 -0.4 0.7"/>
      <mass value="3.2"/>
      <inertia ixx="0.06" ixy="0.002" ixz="-0.001" iyy="0.05" iyz="0.003" izz="0.03"/>
    </inertial>
  </link>
  <joint name="torso_sensor_mount" type="fixed">
    <parent link="torso"/>
    <child link="sensor"/>
    <origin xyz="0.05 0.05 0.3" rpy="0.5 0.1 -0.2"/>
  </joint>
  <link name="sensor">
    <inertial>
      <origin xyz="0.01 0 0.02" rpy="0 0.6 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0008" ixy="0.0001" ixz="0" iyy="0.0006" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="b_left_shoulder" type="revolute">
    <parent link="torso"/>
    <child link="left_upper"/>
    <origin xyz="0 0.15 0.35" rpy="-0.3 0.2 0.1"/>
    <axis xyz="0.3 0.5 -0.8"/>
    <limit effort="50" lower="-1.8" upper="1.6" velocity="2.5"/>
    <dynamics damping="0.2" friction="0.05"/>
  </joint>
  <link name="left_upper">
    <inertial>
      <origin xyz="0 0.12 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <joint name="left_mid_fixed" type="fixed">
    <parent link="left_upper"/>
    <child link="left_mid"/>
    <origin xyz="0 0.25 0" rpy="0.4 -0.2 0.3"/>
  </joint>
  <link name="left_mid">
    <inertial>
      <origin xyz="0.01 0.03 -0.02" rpy="-0.5 0.3 0.8"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0.0004" ixz="0.0002" iyy="0.004" iyz="-0.0003" izz="0.002"/>
    </inertial>
  </link>
  <joint name="left_elbow" type="continuous">
    <parent link="left_mid"/>
    <child link="left_forearm"/>
    <origin xyz="0 0.08 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="30" velocity="4"/>
  </joint>
  <link name="left_forearm">
    <inertial>
      <origin xyz="0.1 0 0.01" rpy="0 0.1 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <joint name="left_wrist" type="revolute">
    <parent link="left_forearm"/>
    <child link="left_hand"/>
    <origin xyz="0.22 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" lower="-3" upper="3" velocity="5"/>
  </joint>
  <link name="left_hand">
    <inertial>
      <origin xyz="0.04 0.01 0" rpy="0.1 0.2 0.3"/>
      <mass value="0.35"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="a_right_slide" type="prismatic">
    <parent link="torso"/>
    <child link="right_slider"/>
    <origin xyz="0 -0.15 0.3" rpy="0.2 0 -0.1"/>
    <axis xyz="1 1 0.5"/>
    <limit effort="200" lower="-0.2" upper="0.3" velocity="0.5"/>
    <dynamics damping="3.0"/>
  </joint>
  <link name="right_slider">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0.5"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="right_roll" type="revolute">
    <parent link="right_slider"/>
    <child link="right_link"/>
    <origin xyz="0 -0.05 0.05" rpy="0 0.3 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="20" lower="-2" upper="2" velocity="3"/>
  </joint>
  <link name="right_link">
    <inertial>
      <origin xyz="0 -0.1 0" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="right_tool_fixed" type="fixed">
    <parent link="right_link"/>
    <child link="right_tool"/>
    <origin xyz="0 -0.2 0.02" rpy="0 0 1.2"/>
  </joint>
  <link name="right_tool">
    <inertial>
      <origin xyz="0.02 0 0.01" rpy="0.7 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002" ixy="0.00001" ixz="0" iyy="0.0003" iyz="0" izz="0.00025"/>
    </inertial>
  </link>
</robot>
