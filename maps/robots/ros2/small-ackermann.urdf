<?xml version="1.0"?>
<!-- The small Ackermann base: base_link on the rear axle, body 0.45 m x 0.25 m from 0.075 m behind
     it. The steering joints' limits are the inner and outer wheel angles of a 30 deg (pi/6)
     bicycle angle for wheelbase 0.30 m and track 0.20 m: inner atan(0.30 / (R - 0.10)), outer
     atan(0.30 / (R + 0.10)) with R = 0.30 / tan(pi/6). Traction wheels: 30 rad/s (1.5 m/s). -->
<robot name="small-ackermann">
  <link name="base_link">
    <collision>
      <origin xyz="0.15 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.45 0.25 0.10"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left_wheel"/>
    <origin xyz="0 0.10 0" rpy="-1.5707963267948966 0 0"/>
    <limit effort="5" velocity="30.0"/>
  </joint>
  <link name="rear_left_wheel"><collision><geometry><cylinder radius="0.05" length="0.03"/></geometry></collision></link>
  <joint name="rear_right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right_wheel"/>
    <origin xyz="0 -0.10 0" rpy="-1.5707963267948966 0 0"/>
    <limit effort="5" velocity="30.0"/>
  </joint>
  <link name="rear_right_wheel"><collision><geometry><cylinder radius="0.05" length="0.03"/></geometry></collision></link>
  <joint name="front_left_steering_joint" type="revolute">
    <parent link="base_link"/><child link="front_left_hub"/>
    <origin xyz="0.30 0.10 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.4509047607092192" upper="0.6206830346775576" effort="2" velocity="3.0"/>
  </joint>
  <link name="front_left_hub"/>
  <joint name="front_right_steering_joint" type="revolute">
    <parent link="base_link"/><child link="front_right_hub"/>
    <origin xyz="0.30 -0.10 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6206830346775576" upper="0.4509047607092192" effort="2" velocity="3.0"/>
  </joint>
  <link name="front_right_hub"/>
</robot>
