# mbl_run: the one tick loop (Runner), the goal-module interface and pacing (DESIGN.md section 3).
add_library(mbl_run runner.cc pacer.cc)
target_link_libraries(mbl_run PUBLIC mbl_core mbl_robot mbl_record)

mbl_test(runner_test SOURCES test/runner_test.cc LIBS mbl_run)
