# A TurtleBot3 Waffle Pi as ROBOTIS's ROS 2 packages publish it: the laser scan on /scan stands
# for the PSDs (the nearest return within 10 degrees of each PSD's direction), no pan servo.
name: TurtleBot3 Waffle Pi
robot: turtlebot3-waffle-pi.robi
namespace: ""
topics:
  cmd_vel: cmd_vel
  odom: odom
  camera: camera/image_raw
  ground_truth: ""          # a real robot has none
scan:
  topic: scan               # sensor_msgs/LaserScan
  sector_deg: 10
timeouts:
  start: 20
  odom: 0.5
  psd: 0.6                  # the LDS-01 turns at 5 Hz
  camera: 1.0
  cmd_vel: 0.5
