# The S4Y EyeBot of s4y.robi as a ROS 2 robot: `mbl run --robot ros2` drives one that publishes
# these topics, and `mbl serve --ros2` publishes them from the simulator (docs/ros2.md).
name: S4Y over ROS 2
robot: builtin:robots/s4y.robi
namespace: ""              # every relative topic below goes under /NAMESPACE/
topics:
  cmd_vel: cmd_vel                     # geometry_msgs/Twist, in (reliable)
  odom: odom                           # nav_msgs/Odometry, out: one control tick per message
  camera: camera/image_raw             # sensor_msgs/Image rgb8 | bgr8 | mono8, 160 x 120
  joint_states: joint_states           # sensor_msgs/JointState with the pan joint
  pan_command: camera_pan/command      # std_msgs/Float64 (rad), in (reliable)
  ground_truth: ground_truth/odom      # the simulator's true pose: scores a run, never steers it
  clock: clock                         # rosgraph_msgs/Clock (the simulator's)
pan_joint: camera_pan
psds:                      # sensor_msgs/Range for each PSD of the robot file
  PSD_FRONT: psd/front
  PSD_LEFT: psd/left
  PSD_RIGHT: psd/right
timeouts:                  # s
  start: 10                # wall time to wait at start for every topic
  odom: 0.5                # wall time without odometry before the robot is stopped
  psd: 0.5                 # robot time a range stream may lag the odometry
  camera: 1.0
  joint_states: 0.5
  cmd_vel: 0.5             # mbl serve stops its robot after this long without cmd_vel
