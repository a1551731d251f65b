# mbl_plan: recipes and the planner, a goal-module that sequences goal-modules.
add_library(mbl_plan planner.cc registry.cc map_file.cc)
target_link_libraries(mbl_plan PUBLIC mbl_core mbl_run PRIVATE yaml-cpp)
mbl_test(planner_test SOURCES test/planner_test.cc test/map_file_test.cc LIBS mbl_plan)
