<?xml version="1.0"?>
<!-- A broken URDF for tests: joint "elbow" names a child link the file does not have. -->
<robot name="bad_link">
  <link name="base"/>
  <link name="link1">
    <inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="link1"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link1"/><child link="link3"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="100" velocity="10"/>
  </joint>
</robot>
