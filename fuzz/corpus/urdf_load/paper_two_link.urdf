<?xml version="1.0"?>
<!-- The two-link arm of Johansson (IEEE TAC 1990), Fig. 2 / eqs 53-56: point masses
     m1 = 1.0 kg, m2 = 10.0 kg at the link ends, l1 = 1.0 m, l2 = 1.0 m, angles
     from the upward vertical about y. The joint angles are relative (q2_rel = q2 - q1). -->
<robot name="paper_two_link">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 1.0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 1.0" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>
  <joint name="q1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="q2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
