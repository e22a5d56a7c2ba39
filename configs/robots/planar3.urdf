<?xml version="1.0"?>
<!-- A 3-DOF planar arm written for this project (no published source: a textbook-style arm of
     three uniform slender rods, lengths 0.5, 0.4, 0.3 m, masses 3, 2, 1 kg, centres of mass at
     mid-length, inertia m l^2 / 12 about the centre of mass). It moves in the vertical x-z
     plane: every joint turns about -y, so q = 0 stretches the arm along +x and a positive q_i
     lifts link i (angles relative to the previous link). Only iyy enters the planar motion
     (ixx, izz are given so that the inertias are physical). The base is welded to the world;
     no <dynamics>: the configuration gives the friction. -->
<robot name="planar3">
  <link name="base">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.0625" iyz="0" izz="0.0625"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.026666666666666672" iyz="0" izz="0.026666666666666672"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.0075" iyz="0" izz="0.0075"/>
    </inertial>
  </link>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
</robot>
