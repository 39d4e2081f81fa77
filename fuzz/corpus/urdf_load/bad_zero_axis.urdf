<?xml version="1.0"?>
<robot name="zeroaxis">
  <link name="base"/>
  <link name="slider"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="slider"/><axis xyz="0 0 0"/><limit effort="10" lower="0" upper="1" velocity="1"/></joint>
</robot>
