# ackermann_steering_controller parameters of the small Ackermann base (../small-ackermann.toml):
# wheelbase 0.30 m, front (steered) track 0.20 m, rear track 0.20 m, wheel radius 0.05 m.
controller_manager:
  ros__parameters:
    update_rate: 50
    ackermann_steering_controller:
      type: ackermann_steering_controller/AckermannSteeringController

ackermann_steering_controller:
  ros__parameters:
    front_steering: true
    rear_wheels_names: [rear_left_wheel_joint, rear_right_wheel_joint]
    front_wheels_names: [front_left_steering_joint, front_right_steering_joint]
    wheelbase: 0.30
    front_wheel_track: 0.20
    rear_wheel_track: 0.20
    front_wheels_radius: 0.05
    rear_wheels_radius: 0.05
