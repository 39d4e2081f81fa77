<?xml version="1.0"?>
<!-- A three-joint arm for the optctl-dyn example: a vertical revolute base joint and two
     pitch joints, uniform rods of 1.0, 0.8 and 0.6 m. -->
<robot name="three_link">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.25"/>
      <mass value="3.0"/>
      <inertia ixx="0.0625" ixy="0" ixz="0" iyy="0.0625" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.4"/>
      <mass value="2.0"/>
      <inertia ixx="0.1067" ixy="0" ixz="0" iyy="0.1067" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.3"/>
      <mass value="1.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="2"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="2"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0.8"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="50" velocity="2"/>
  </joint>
</robot>
