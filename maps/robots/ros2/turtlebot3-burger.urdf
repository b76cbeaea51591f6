<?xml version="1.0"?>
<!-- A plain URDF of the TurtleBot3 Burger's base with the published geometry (wheel radius
     0.033 m, wheels 0.080 m either side of the base frame, 0.018 m wide); the wheel joints carry
     the speed limit of ../turtlebot3-burger.toml (6.6667 rad/s = 0.22 m/s at the rim). -->
<robot name="turtlebot3-burger">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <collision>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <geometry><box size="0.140 0.140 0.143"/></geometry>
    </collision>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0.0 0.08 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1.0" velocity="6.6667"/>
  </joint>
  <link name="wheel_left_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0.0 -0.08 0.023" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1.0" velocity="6.6667"/>
  </joint>
  <link name="wheel_right_link">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
  </link>
</robot>
