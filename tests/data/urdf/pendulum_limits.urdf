<?xml version="1.0"?>
<!-- A 1 kg point-like pendulum on a revolute joint limited to [-0.5, 0.5] rad (tests/test_robots.cpp,
     Robots.JointLimitsAreASpringPastTheLimit). Written for fxsmc's tests. -->
<robot name="pendulum_limits">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/>
    </inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5" upper="0.5" effort="100" velocity="10"/>
  </joint>
</robot>
