# Google Benchmark targets (see README, Performance).
add_executable(mbl_bench_engine bench_engine.cc)
target_link_libraries(mbl_bench_engine PRIVATE mbl_core benchmark::benchmark benchmark::benchmark_main)

# Simulator real-time factor in japan-1982.maz (physics + PSDs, and with the camera).
add_executable(mbl_bench_sim bench_sim.cc)
target_link_libraries(mbl_bench_sim PRIVATE mbl_sim benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(mbl_bench_sim PRIVATE MBL_THIRD_PARTY_DIR="${MBL_THIRD_PARTY_DIR}")

# One perception update per 160x120 frame (edges + map update + derived arrays).
add_executable(mbl_bench_perception bench_perception.cc)
target_link_libraries(mbl_bench_perception PRIVATE mbl_perception benchmark::benchmark benchmark::benchmark_main)

# Q-learning in the kinematic mode: 8 simulated hours (issue target: <= 2 s wall).
add_executable(mbl_bench_learn bench_learn.cc)
target_link_libraries(mbl_bench_learn PRIVATE mbl_learn benchmark::benchmark benchmark::benchmark_main)

# A 15-minute navigation run at --speed max in a micromouse maze the robot does not solve, so it
# runs the full 900 s (issue target: well under 2 s of wall time).
add_executable(mbl_bench_nav bench_nav.cc)
target_link_libraries(mbl_bench_nav PRIVATE mbl_app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(mbl_bench_nav PRIVATE MBL_THIRD_PARTY_DIR="${MBL_THIRD_PARTY_DIR}")

# The recorder's writer alone over 15 simulated minutes of ticks (issue target: --record <= 15 %).
add_executable(mbl_bench_record bench_record.cc)
target_link_libraries(mbl_bench_record PRIVATE mbl_app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(mbl_bench_record PRIVATE MBL_THIRD_PARTY_DIR="${MBL_THIRD_PARTY_DIR}")

# A2: a 10-minute push run at --speed max (issue target: under 2 s of wall time).
add_executable(mbl_bench_push bench_push.cc)
target_link_libraries(mbl_bench_push PRIVATE mbl_app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(mbl_bench_push PRIVATE MBL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
