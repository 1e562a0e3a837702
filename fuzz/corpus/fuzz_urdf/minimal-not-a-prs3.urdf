<?xml version="1.0"?>
<robot name="one_link">
  <link name="base"/>
  <link name="slider_1"><inertial><mass value="0.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="slider_1_joint" type="prismatic">
    <parent link="base"/><child link="slider_1"/><origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.3" effort="0" velocity="0"/>
  </joint>
  <loop_joint name="leg_2_sphere" type="spherical"><link1 link="slider_1" xyz="0 0 0"/><link2 link="base" xyz="0 0 0"/></loop_joint>
  <transmission name="t"><joint name="slider_1_joint"/></transmission>
</robot>
