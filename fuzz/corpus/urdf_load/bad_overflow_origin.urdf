<?xml version="1.0"?>
<robot name="c"><link name="base"/><link name="tip"><inertial><origin xyz="0.1 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><origin xyz="1e300 0 0"/><axis xyz="0 1 0"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>
</robot>
