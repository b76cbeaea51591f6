# diff_drive_controller parameters of the warehouse AMR (../warehouse-amr.toml) in the older flat
# layout, limits written as nested maps. No URDF: the wheel limits follow from the body limits.
base_controller:
  type: diff_drive_controller/DiffDriveController
  left_wheel_names: ["left_drive_joint"]
  right_wheel_names: ["right_drive_joint"]
  wheel_separation: 0.46
  wheel_radius: 0.10
  linear:
    x:
      max_velocity: 1.5
      min_velocity: -0.5
      max_acceleration: 1.0
      max_deceleration: -1.5
  angular:
    z:
      max_velocity: 1.0
