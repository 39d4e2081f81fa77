<?xml version="1.0"?>
<robot name="c"><link name="base"/><link name="tip"><inertial><origin xyz="1e200 0 0"/><mass value="1e300"/><inertia ixx="1e300" ixy="0" ixz="0" iyy="1e300" iyz="0" izz="1e300"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>
</robot>
