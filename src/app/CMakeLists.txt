add_executable(mbl
  main.cc
  cmd_check.cc
  cmd_select.cc
  cmd_vocabulary.cc
  cmd_scene.cc
  cmd_draw.cc
  cmd_render.cc
  cmd_drive.cc
  cmd_perceive.cc
  cmd_run.cc
  cmd_eval.cc
  cmd_plan.cc
  cmd_learn.cc
  cmd_record.cc
  cmd_console.cc
  console_live.cc
  console_qwindow.cc
  console_replay.cc
)
# Building, running and recording a scene's run (mbl run, eval, plan, replay, console, learn
# --sim; the navigation benchmarks link it too).
add_library(mbl_app STATIC run_scene.cc record_run.cc scene_args.cc sim_training.cc)
target_link_libraries(mbl_app PUBLIC mbl_run mbl_plan mbl_nav mbl_sim mbl_learn mbl_record CLI11::CLI11)
target_compile_definitions(mbl_app PRIVATE MBL_VERSION="${PROJECT_VERSION}")  # recordings name it

target_link_libraries(mbl PRIVATE mbl_app mbl_core mbl_sim mbl_nav CLI11::CLI11)
target_link_libraries(mbl PRIVATE mbl::opencv)  # mbl perceive draws the map
target_link_libraries(mbl PRIVATE mbl_perception)
target_link_libraries(mbl PRIVATE mbl_learn)  # mbl learn, mbl demo, --driver learned
target_link_libraries(mbl PRIVATE mbl_record)  # --record, why, path, replay
find_package(Threads REQUIRED)
target_link_libraries(mbl PRIVATE Threads::Threads)  # mbl eval --jobs
target_compile_definitions(mbl PRIVATE MBL_VERSION="${PROJECT_VERSION}")
# mbl console serves the built page: building mbl builds it too (when its npm packages are there).
if(TARGET mbl_web)
  add_dependencies(mbl mbl_web)
endif()
target_link_libraries(mbl PRIVATE mbl_console)  # mbl console
target_compile_definitions(mbl PRIVATE MBL_WEB_DIST="${MBL_WEB_DIST}")

# The live console's run mode.
mbl_test(mbl_console_mode_test SOURCES test/console_mode_test.cc LIBS mbl_core)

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
