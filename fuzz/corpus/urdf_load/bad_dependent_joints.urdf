<?xml version="1.0"?>
<robot name="c"><link name="base"/><link name="mid"/><link name="tip"><inertial><origin xyz="0.1 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="mid"/><axis xyz="0 0 1"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>
<joint name="j2" type="revolute"><parent link="mid"/><child link="tip"/><axis xyz="0 0 1"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>
</robot>
