<?xml version="1.0"?>
<!-- 3-PRS 'huang2025' written by pkmcore (write_prs3_urdf); convention:
     docs/robot-format.md §URDF. Zero configuration = home pose (sliders at h = 0, platform
     level at z = -0.2537715508089904 m). Joint <limit>s and transmission reductions are
     informational: the robot YAML's limits/actuator keys are authoritative. Links that move
     but are no body of the model carry a negligible 1e-09 kg and 1e-12 kg m²
     (sliders: that rotational inertia, a slider only translates; rods: at least that axial
     moment, which enters no dynamics) so MuJoCo loads the file. -->
<robot name="huang2025">
  <material name="column"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="slider"><color rgba="0.2 0.4 0.8 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.1 1"/></material>
  <material name="platform"><color rgba="0.3 0.7 0.3 1"/></material>

  <!-- base frame W: origin at the centre of the column circle, Z up; the three columns -->
  <link name="base">
    <visual>
      <origin xyz="0.3428125 0 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009375" length="1.2375"/></geometry>
      <material name="column"/>
    </visual>
    <collision>
      <origin xyz="0.3428125 0 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009375" length="1.2375"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.17140624999999993 0.2968843337348529 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009375" length="1.2375"/></geometry>
      <material name="column"/>
    </visual>
    <collision>
      <origin xyz="-0.17140624999999993 0.2968843337348529 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009375" length="1.2375"/></geometry>
    </collision>
    <visual>
      <origin xyz="-0.17140625000000015 -0.2968843337348528 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009375" length="1.2375"/></geometry>
      <material name="column"/>
    </visual>
    <collision>
      <origin xyz="-0.17140625000000015 -0.2968843337348528 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009375" length="1.2375"/></geometry>
    </collision>
  </link>

  <!-- leg 1: column at azimuth 0 deg -->
  <link name="slider_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.646"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0375 0.0375 0.0375"/></geometry>
      <material name="slider"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0375 0.0375 0.0375"/></geometry>
    </collision>
  </link>
  <joint name="slider_1_joint" type="prismatic">
    <parent link="base"/>
    <child link="slider_1"/>
    <origin xyz="0.31 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1" effort="328" velocity="1"/>
  </joint>
  <link name="rod_1">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.578"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="0.004295" iyz="0" izz="0.004295"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.24"/></geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.24"/></geometry>
    </collision>
  </link>
  <joint name="rod_1_joint" type="revolute">
    <parent link="slider_1"/>
    <child link="rod_1"/>
    <origin xyz="0 0 0" rpy="0 2.133332571338752 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6097337957404532" upper="0.4846613066527421" effort="98.39999999999999" velocity="3.3333333333333335"/>
  </joint>
  <!-- massless cut link at the spherical joint of leg 1 -->
  <link name="rod_1_tip"/>
  <joint name="rod_1_tip_joint" type="fixed">
    <parent link="rod_1"/>
    <child link="rod_1_tip"/>
    <origin xyz="0.3 0 0" rpy="0 -2.133332571338752 0"/>
  </joint>

  <!-- leg 2: column at azimuth 120 deg -->
  <link name="slider_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.646"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0375 0.0375 0.0375"/></geometry>
      <material name="slider"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0375 0.0375 0.0375"/></geometry>
    </collision>
  </link>
  <joint name="slider_2_joint" type="prismatic">
    <parent link="base"/>
    <child link="slider_2"/>
    <origin xyz="-0.15499999999999994 0.268467875173176 0" rpy="0 0 2.0943951023931953"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1" effort="328" velocity="1"/>
  </joint>
  <link name="rod_2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.578"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="0.004295" iyz="0" izz="0.004295"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.24"/></geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.24"/></geometry>
    </collision>
  </link>
  <joint name="rod_2_joint" type="revolute">
    <parent link="slider_2"/>
    <child link="rod_2"/>
    <origin xyz="0 0 0" rpy="0 2.133332571338752 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6097337957404532" upper="0.4846613066527421" effort="98.39999999999999" velocity="3.3333333333333335"/>
  </joint>
  <!-- massless cut link at the spherical joint of leg 2 -->
  <link name="rod_2_tip"/>
  <joint name="rod_2_tip_joint" type="fixed">
    <parent link="rod_2"/>
    <child link="rod_2_tip"/>
    <origin xyz="0.3 0 0" rpy="0 -2.133332571338752 0"/>
  </joint>

  <!-- leg 3: column at azimuth 240 deg -->
  <link name="slider_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.646"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0375 0.0375 0.0375"/></geometry>
      <material name="slider"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0375 0.0375 0.0375"/></geometry>
    </collision>
  </link>
  <joint name="slider_3_joint" type="prismatic">
    <parent link="base"/>
    <child link="slider_3"/>
    <origin xyz="-0.15500000000000014 -0.2684678751731759 0" rpy="0 0 4.1887902047863905"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1" effort="328" velocity="1"/>
  </joint>
  <link name="rod_3">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.578"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="0.004295" iyz="0" izz="0.004295"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.24"/></geometry>
      <material name="rod"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.0075" length="0.24"/></geometry>
    </collision>
  </link>
  <joint name="rod_3_joint" type="revolute">
    <parent link="slider_3"/>
    <child link="rod_3"/>
    <origin xyz="0 0 0" rpy="0 2.133332571338752 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6097337957404532" upper="0.4846613066527421" effort="98.39999999999999" velocity="3.3333333333333335"/>
  </joint>
  <!-- massless cut link at the spherical joint of leg 3 -->
  <link name="rod_3_tip"/>
  <joint name="rod_3_tip_joint" type="fixed">
    <parent link="rod_3"/>
    <child link="rod_3_tip"/>
    <origin xyz="0.3 0 0" rpy="0 -2.133332571338752 0"/>
  </joint>

  <!-- spherical joint of leg 1 as three revolute joints through one point; their links
       carry the negligible inertia -->
  <link name="rod_1_sphere_x">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-09"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>
  <joint name="rod_1_sphere_x_joint" type="continuous">
    <parent link="rod_1_tip"/>
    <child link="rod_1_sphere_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="98.39999999999999" velocity="3.3333333333333335"/>
  </joint>
  <link name="rod_1_sphere_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-09"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>
  <joint name="rod_1_sphere_y_joint" type="continuous">
    <parent link="rod_1_sphere_x"/>
    <child link="rod_1_sphere_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="98.39999999999999" velocity="3.3333333333333335"/>
  </joint>
  <link name="rod_1_sphere_z">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-09"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/>
    </inertial>
  </link>
  <joint name="rod_1_sphere_z_joint" type="continuous">
    <parent link="rod_1_sphere_y"/>
    <child link="rod_1_sphere_z"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="98.39999999999999" velocity="3.3333333333333335"/>
  </joint>
  <link name="platform">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.15"/>
      <inertia ixx="0.0324" ixy="0" ixz="0" iyy="0.0324" iyz="0" izz="0.0645"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.015"/></geometry>
      <material name="platform"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.015"/></geometry>
    </collision>
  </link>
  <joint name="platform_joint" type="fixed">
    <parent link="rod_1_sphere_z"/>
    <child link="platform"/>
    <origin xyz="-0.15 0 0" rpy="0 0 0"/>
  </joint>

  <!-- loop closures (not part of standard URDF; urdfdom ignores them) -->
  <loop_joint name="leg_2_sphere" type="spherical">
    <link1 link="rod_2_tip" xyz="0 0 0"/>
    <link2 link="platform" xyz="-0.07499999999999997 0.1299038105676658 0"/>
  </loop_joint>
  <loop_joint name="leg_3_sphere" type="spherical">
    <link1 link="rod_3_tip" xyz="0 0 0"/>
    <link2 link="platform" xyz="-0.07500000000000007 -0.12990381056766576 0"/>
  </loop_joint>

  <!-- actuated joints: ball screws, motor angle = 2π/lead · h -->
  <transmission name="slider_1_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="slider_1_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_1">
      <mechanicalReduction>1256.6370614359173</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="slider_2_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="slider_2_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_2">
      <mechanicalReduction>1256.6370614359173</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="slider_3_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="slider_3_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor_3">
      <mechanicalReduction>1256.6370614359173</mechanicalReduction>
    </actuator>
  </transmission>
</robot>
