<?xml version="1.0"?>
<robot name="leaf">
  <link name="base"/>
  <link name="tip"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="wrist" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
</robot>
