<?xml version="1.0"?>
<robot name="nan">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 NaN 0"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
</robot>
