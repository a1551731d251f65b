add_library(mbl_nav
  baselines.cc
  driver.cc
  explore_map.cc
  localizer.cc
  nav_actions.cc
  nav_config.cc
  nav_monitors.cc
  navigation_module.cc
  progress_watch.cc
)
target_link_libraries(mbl_nav PUBLIC mbl_core mbl_robot mbl_perception mbl_run PRIVATE yaml-cpp)

mbl_test(mbl_nav_test SOURCES test/navigation_test.cc LIBS mbl_nav nlohmann_json::nlohmann_json)
add_dependencies(mbl_nav_test mbl)

# The live-control hooks the operator console uses, on a simulated robot.
mbl_test(mbl_nav_live_test SOURCES test/live_control_test.cc LIBS mbl_nav mbl_sim)

# The explorer's grid against the ground truth of a shared micromouse maze.
mbl_test(mbl_nav_explore_test SOURCES test/explore_map_test.cc LIBS mbl_nav mbl_sim)
