<?xml version="1.0"?>
<robot name="ball">
  <link name="base"/>
  <link name="body"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hip" type="ball"><parent link="base"/><child link="body"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
</robot>
