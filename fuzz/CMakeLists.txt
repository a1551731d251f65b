# libFuzzer targets, built with the fuzz preset (clang). scripts/fuzz.sh runs each briefly.
# mbl_fuzz_target(NAME SOURCE LIBS...): a libFuzzer binary with ASan + UBSan.
function(mbl_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

mbl_fuzz_target(fuzz_mbt fuzz_mbt.cc mbl_core)

# Scene and robot file parsers (text buffers only; no disk).
# Each loaded world is then simulated with perception for a few ticks (world_check.h).
mbl_fuzz_target(fuzz_robi fuzz_robi.cc mbl_sim mbl_perception)
mbl_fuzz_target(fuzz_maz fuzz_maz.cc mbl_sim mbl_perception)
mbl_fuzz_target(fuzz_wld fuzz_wld.cc mbl_sim mbl_perception)
mbl_fuzz_target(fuzz_sim fuzz_sim.cc mbl_sim mbl_perception)
mbl_fuzz_target(fuzz_micromouse fuzz_micromouse.cc mbl_sim mbl_perception)

# Noise files (src/sim/noise.h).
mbl_fuzz_target(fuzz_noise fuzz_noise.cc mbl_sim)

# qtable.q and demonstration files (src/learn).
mbl_fuzz_target(fuzz_qtable fuzz_qtable.cc mbl_learn)

# The MCAP reader (recordings from crashed or foreign writers).
mbl_fuzz_target(fuzz_mcap fuzz_mcap.cc mbl_record)

# Recorded images as the console's replay reads them (ROS 2 Image / CompressedImage, JPEG).
mbl_fuzz_target(fuzz_image fuzz_image.cc mbl_record)

# The frame reader (/frame and /map messages back into Frames: what reads writes the same again).
mbl_fuzz_target(fuzz_frame fuzz_frame.cc mbl_record)

# The console's operator commands (/command payloads, rule_add text and support).
mbl_fuzz_target(fuzz_console_command fuzz_console_command.cc mbl_console mbl_core)

# World memory files (`--map-in`: map_server YAML + PGM).
mbl_fuzz_target(fuzz_map fuzz_map.cc mbl_plan)
mbl_fuzz_target(fuzz_profile fuzz_profile.cc mbl_ros2)

# Results logs of batches and the run records in them (src/batch/results_log.h, app/eval.h).
mbl_fuzz_target(fuzz_results_log fuzz_results_log.cc mbl_app)
