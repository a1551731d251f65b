# mbl_ros2: a Robot over DDS with ROS 2's conventions, and the simulator served as a ROS 2 robot
# (DESIGN.md section 3). Cyclone DDS from Debian (cyclonedds-dev; idlc from cyclonedds-tools).
find_package(CycloneDDS CONFIG REQUIRED)
find_program(MBL_IDLC idlc REQUIRED)

# The ROS 2 messages as C structs and topic descriptors. -t: no XTypes type information, as
# ROS 2's rmw_cyclonedds sends none, so endpoints match on type names alone.
set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_messages.idl)
set(_idl_out ${CMAKE_CURRENT_BINARY_DIR}/idl)
add_custom_command(
  OUTPUT ${_idl_out}/ros2_messages.c ${_idl_out}/ros2_messages.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_idl_out}
  COMMAND ${MBL_IDLC} -t -x final -o ${_idl_out} ${_idl}
  DEPENDS ${_idl}
  COMMENT "idlc: ROS 2 messages")
add_library(mbl_ros2_messages STATIC ${_idl_out}/ros2_messages.c)
# SYSTEM: its names (ROS 2's, with double underscores) are not ours to lint.
target_include_directories(mbl_ros2_messages SYSTEM PUBLIC $<BUILD_INTERFACE:${_idl_out}>)
target_link_libraries(mbl_ros2_messages PUBLIC CycloneDDS::ddsc)
# Generated C: the project's C++ warning flags do not apply to it.
target_compile_options(mbl_ros2_messages PRIVATE -w)
set_target_properties(mbl_ros2_messages PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(mbl_ros2 calibrate.cc dds.cc profile.cc ros2_robot.cc sim_server.cc)
target_include_directories(mbl_ros2 PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(mbl_ros2 PUBLIC mbl_robot mbl_ros2_messages PRIVATE mbl_sim mbl_run yaml-cpp)

mbl_test(ros2_test SOURCES test/calibrate_test.cc test/dds_test.cc test/profile_test.cc test/ros2_robot_test.cc LIBS mbl_ros2 mbl_sim)
target_include_directories(ros2_test SYSTEM PRIVATE ${_idl_out})

# mbl serve and mbl run --robot ros2 end to end, as processes (runs the mbl binary).
mbl_test(ros2_cli_test SOURCES test/ros2_cli_test.cc LIBS mbl_ros2_messages nlohmann_json::nlohmann_json)
target_include_directories(ros2_cli_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
add_dependencies(ros2_cli_test mbl)
