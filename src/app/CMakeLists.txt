# The command line as a library (mbl::Main over a Registry, app/builtins.h): the `mbl`
# executable is Main over Builtins(), and a user's executable is Main over their own registry.
add_library(mbl_app STATIC
  builtins.cc
  main.cc
  run_scene.cc record_run.cc scene_args.cc sim_training.cc eval.cc eval_report.cc report.cc
  cmd_check.cc cmd_select.cc cmd_vocabulary.cc cmd_scene.cc cmd_draw.cc cmd_render.cc cmd_drive.cc
  cmd_perceive.cc cmd_run.cc cmd_eval.cc cmd_plan.cc cmd_learn.cc cmd_record.cc cmd_console.cc cmd_serve.cc cmd_calibrate.cc
  console_live.cc console_qwindow.cc console_replay.cc
)
find_package(Threads REQUIRED)
target_link_libraries(mbl_app PUBLIC mbl_run mbl_plan mbl_nav mbl_push mbl_sim mbl_learn mbl_record mbl_perception
                      mbl_console mbl_batch mbl_core CLI11::CLI11 Threads::Threads mbl::opencv PRIVATE mbl_ros2)
# Recordings and --version name the version; the console serves the built page.
target_compile_definitions(mbl_app PRIVATE MBL_VERSION="${PROJECT_VERSION}" MBL_WEB_DIST="${MBL_WEB_DIST}")
# Reports name the commit they were made with: mbl_commit.h from `git describe`, rewritten by
# every build only when it changed.
set(MBL_COMMIT_HEADER ${PROJECT_BINARY_DIR}/generated/mbl_commit.h)
add_custom_target(mbl_commit_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${MBL_COMMIT_HEADER} -P ${PROJECT_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${MBL_COMMIT_HEADER})
add_dependencies(mbl_app mbl_commit_header)
target_include_directories(mbl_app PRIVATE ${PROJECT_BINARY_DIR}/generated)

add_executable(mbl mbl_main.cc)
target_link_libraries(mbl PRIVATE mbl_app)
# mbl console serves the built page: building mbl builds it too (when its npm packages are there).
if(TARGET mbl_web)
  add_dependencies(mbl mbl_web)
endif()

# The live console's run mode.
mbl_test(mbl_console_mode_test SOURCES test/console_mode_test.cc LIBS mbl_core)

# A recorded render and its noise draws give the pixels the robot saw.
mbl_test(mbl_record_camera_test SOURCES test/record_camera_test.cc LIBS mbl_app)

# Learning in the simulator (a whole goal-module driving the learning driver).
mbl_test(mbl_sim_training_test SOURCES test/sim_training_test.cc LIBS mbl_app)

# The command line end to end (runs the mbl binary).
mbl_test(mbl_cli_test SOURCES test/cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(mbl_cli_test mbl)

# mbl learn / demo / run --driver learned end to end.
mbl_test(mbl_learn_cli_test SOURCES test/learn_cli_test.cc LIBS nlohmann_json::nlohmann_json)
add_dependencies(mbl_learn_cli_test mbl)

# Recording, why, path and replay end to end.
mbl_test(mbl_record_cli_test SOURCES test/record_cli_test.cc LIBS nlohmann_json::nlohmann_json mbl_record)
add_dependencies(mbl_record_cli_test mbl)

# The commands README.md and docs/ show exist with the options they show.
mbl_test(mbl_docs_test SOURCES test/docs_test.cc)
add_dependencies(mbl_docs_test mbl)

# Evaluations and learning experiments as batches on MPI ranks (mbl under mpirun).
find_program(MBL_MPIRUN mpirun)
if(MBL_WITH_MPI AND MBL_MPIRUN AND NOT MBL_TSAN)
  mbl_test(mbl_eval_batch_test SOURCES test/eval_batch_test.cc LIBS nlohmann_json::nlohmann_json)
  add_dependencies(mbl_eval_batch_test mbl)
endif()
