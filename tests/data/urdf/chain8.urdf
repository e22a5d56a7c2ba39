<?xml version="1.0"?>
<!-- fxsmc test (tests/test_urdf_files.cpp): an 8-joint serial chain of uniform 0.1 m, 0.5 kg rods,
     one joint more than a URDF run is compiled for (kMaxUrdfJoints = 7). -->
<robot name="chain8">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint4" type="continuous">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint5" type="continuous">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint6" type="continuous">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint7" type="continuous">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="link8">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00001" ixy="0" ixz="0" iyy="0.000417" iyz="0" izz="0.000417"/>
    </inertial>
  </link>
  <joint name="joint8" type="continuous">
    <parent link="link7"/>
    <child link="link8"/>
    <origin xyz="0.1 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
</robot>
