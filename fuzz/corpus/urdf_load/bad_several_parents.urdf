<?xml version="1.0"?>
<robot name="twoparents">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="b"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j_base_a" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
  <joint name="j_base_b" type="revolute"><parent link="base"/><child link="b"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
  <joint name="j_a_b" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
</robot>
