<?xml version="1.0" ?>
<!-- fxsmc test arm (tests/test_urdf_files.cpp): the masses, centres of mass and joint offsets of the UR5's
     base, shoulder, upper arm and forearm (ros-industrial universal_robot, ur_description
     ur5.urdf.xacro), its wrist left out; inertias rounded. ros_arm.urdf without its geometry, transmissions
     and gazebo tags. -->
<robot name="ros_arm">
  <link name="world"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin rpy="0.0 0.0 0.0" xyz="0.0 0.0 0.0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <mass value="4.0"/>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.05"/>
      <inertia ixx="0.00443" ixy="0.0" ixz="0.0" iyy="0.00443" iyz="0.0" izz="0.0072"/>
    </inertial>
  </link>
  <link name="shoulder_link">
    <inertial>
      <mass value="3.7"/>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.0"/>
      <inertia ixx="0.0103" ixy="0.0" ixz="0.0" iyy="0.0103" iyz="0.0" izz="0.00666"/>
    </inertial>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <mass value="8.393"/>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.2125"/>
      <inertia ixx="0.1338" ixy="0.0" ixz="0.0" iyy="0.1338" iyz="0.0" izz="0.0151"/>
    </inertial>
  </link>
  <link name="forearm_link">
    <inertial>
      <mass value="2.275"/>
      <origin rpy="0 0 0" xyz="0.0 0.0 0.196"/>
      <inertia ixx="0.0312" ixy="0.0" ixz="0.0" iyy="0.0312" iyz="0.0" izz="0.00409"/>
    </inertial>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin rpy="0.0 0.0 0.0" xyz="0 0 0.089159"/>
    <axis xyz="0 0 1"/>
    <limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin rpy="0.0 0.0 0.0" xyz="0 0.13585 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin rpy="0.0 0.0 0.0" xyz="0 -0.1197 0.425"/>
    <axis xyz="0 1 0"/>
    <limit effort="150.0" lower="-3.14159265" upper="3.14159265" velocity="3.15"/>
    <dynamics damping="0.5" friction="0.0"/>
  </joint>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="forearm_link"/>
    <child link="ee_link"/>
    <origin rpy="0.0 0.0 1.5707963" xyz="0.0 0.0 0.39225"/>
  </joint>
  <link name="ee_link">
  </link>
  <link name="tool0"/>
  <joint name="ee_link-tool0_fixed_joint" type="fixed">
    <origin rpy="-1.5707963 0 -1.5707963" xyz="0 0 0"/>
    <parent link="ee_link"/>
    <child link="tool0"/>
  </joint>
</robot>
