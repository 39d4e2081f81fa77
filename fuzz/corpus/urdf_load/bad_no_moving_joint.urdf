<?xml version="1.0"?>
<robot name="statue">
  <link name="base"/>
  <link name="plinth"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="base"/><child link="plinth"/></joint>
</robot>
