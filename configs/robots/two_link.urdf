<?xml version="1.0"?>
<!-- The two-link planar arm of configs/examples/two_link.toml (plant.model = "two-link",
     docs/plants.md) written as a URDF for fxsmc: uniform slender rods of 1 kg and 1 m, centre of
     mass at mid-length, inertia m l^2 / 12 about the centre of mass (a textbook-style arm chosen
     for this project). The arm moves in the vertical x-z plane: both joints turn about -y, so
     q1 = 0 points link 1 along +x and a positive q1 lifts it (angles from the horizontal, q2
     relative), as in the hand-written model. Only iyy enters the planar motion (ixx of a slender
     rod is ~0; 1e-6 keeps DART's inertia check quiet). No <dynamics>: the configuration gives the
     friction. -->
<robot name="two_link">
  <!-- The base is welded to the world: its inertia never enters the dynamics (given so that
       DART has no massless body to warn about). -->
  <link name="base">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
</robot>
