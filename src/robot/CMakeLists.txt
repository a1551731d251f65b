# mbl_robot: RobotSpec and .robi files, SensorData/Command, the Robot interface, the driving contract (see DESIGN.md section 3).
add_library(mbl_robot
  robot_file.cc
  text_scan.cc
  camera_model.cc
  driving.cc
)
target_include_directories(mbl_robot PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(mbl_robot PUBLIC mbl_core)

mbl_test(robot_file_test SOURCES test/robot_file_test.cc test/text_scan_test.cc LIBS mbl_robot)
mbl_test(camera_model_test SOURCES test/camera_model_test.cc test/geometry_test.cc LIBS mbl_robot)
