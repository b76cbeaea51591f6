# ros2_control parameters for the TurtleBot3 Burger (values of ROBOTIS' published specification:
# wheel radius 0.033 m, wheel separation 0.160 m, 0.22 m/s, 2.84 rad/s). The acceleration limit is
# our assumption (0.66 m/s^2, 20 rad/s^2 at the wheel), as in ../turtlebot3-burger.toml.
controller_manager:
  ros__parameters:
    update_rate: 100
    diff_drive_controller:
      type: diff_drive_controller/DiffDriveController
    joint_state_broadcaster:
      type: joint_state_broadcaster/JointStateBroadcaster

diff_drive_controller:
  ros__parameters:
    left_wheel_names: ["wheel_left_joint"]
    right_wheel_names: ["wheel_right_joint"]
    wheel_separation: 0.160
    wheel_radius: 0.033
    wheel_separation_multiplier: 1.0
    left_wheel_radius_multiplier: 1.0
    right_wheel_radius_multiplier: 1.0
    base_frame_id: base_footprint
    odom_frame_id: odom
    linear.x.has_velocity_limits: true
    linear.x.max_velocity: 0.22
    linear.x.min_velocity: -0.22
    linear.x.has_acceleration_limits: true
    linear.x.max_acceleration: 0.66
    angular.z.has_velocity_limits: true
    angular.z.max_velocity: 2.84
    angular.z.min_velocity: -2.84
