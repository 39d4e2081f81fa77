<?xml version="1.0"?>
<robot name="gripper">
  <link name="base"/>
  <link name="finger_left"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="finger_right"><inertial><origin xyz="0 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="finger_joint1" type="prismatic"><parent link="base"/><child link="finger_left"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/></joint>
  <joint name="finger_joint2" type="prismatic"><parent link="base"/><child link="finger_right"/><axis xyz="0 0 1"/><limit effort="10" lower="-1" upper="1" velocity="1"/><mimic joint="finger_joint1"/></joint>
</robot>
