<?xml version="1.0"?>
<!-- The paper's two-link arm (as fixtures/paper_two_link.urdf) with effort limits of 40 N m,
     used to check that torque limits are clipped, counted and reported. -->
<robot name="torque_limited_two_link">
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
  <joint name="q1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" lower="-6.3" upper="6.3" velocity="10"/>
  </joint>
  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="40" lower="-6.3" upper="6.3" velocity="10"/>
  </joint>
</robot>
