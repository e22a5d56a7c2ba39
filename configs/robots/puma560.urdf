<?xml version="1.0"?>
<!-- PUMA 560 (6 revolute joints), written for fxsmc from published parameters:
     kinematics (standard Denavit-Hartenberg) and link masses, centres of mass and inertias
     about the centres of mass as given by P. I. Corke, "A Robotics Toolbox for MATLAB", IEEE
     Robotics & Automation Magazine 3(1), 1996 (mdl_puma560), which takes the inertial
     parameters from B. Armstrong, O. Khatib and J. Burdick, "The explicit dynamic model and
     inertial parameters of the PUMA 560 arm", Proc. IEEE ICRA 1986, pp. 510-518.
     Link frames: link i's URDF frame sits on joint i's axis (z); its inertial frame is DH frame
     i, so <inertial> carries DH's (a_i, d_i, alpha_i) and the centre of mass r_i in frame i.
     Motor rotor inertias and gear ratios are not modelled (link dynamics only); no friction.
     Link 1 has no published mass (its centre of mass is on joint 1's axis, so its mass never
     enters the dynamics): 1 kg is given here, and its two inertias about axes normal to joint 1
     (which never enter either) are set to 0.175 kg m^2 to make a physical inertia; the
     published 0.35 kg m^2 about joint 1 is kept. The base is welded to the world. -->
<robot name="puma560">
  <link name="base">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.175" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0.175"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.4508" rpy="1.5707963267948966 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.2" upper="3.2" effort="100" velocity="10"/>
  </joint>
</robot>
