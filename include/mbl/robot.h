#pragma once
// The robot as a goal-module sees it: SensorData (PSDs, camera frame and pan, odometry, time),
// Command (v, omega, camera pan), RobotSpec (sensors, mounting, limits), Pose2 and Vec2 (m, rad),
// CameraModel (a pixel's ray and floor point; where a point shows in the image).
#include "robot/camera_model.h"
#include "robot/geometry.h"
#include "robot/robot_spec.h"
#include "robot/sensor_data.h"
