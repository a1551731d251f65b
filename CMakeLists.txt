cmake_minimum_required(VERSION 3.25)
project(mbl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MBL_WERROR "Treat warnings as errors" ON)
option(MBL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MBL_TSAN "Build with ThreadSanitizer" OFF)
option(MBL_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(MBL_BENCH "Build Google Benchmark targets" ON)

# ccache (Debian's package) when installed: rebuilding, in another clone too, compiles only what
# changed. scripts/build.sh sets CCACHE_BASEDIR so that clones at other paths share the cache.
find_program(MBL_CCACHE ccache)
if(MBL_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${MBL_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${MBL_CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow $<$<COMPILE_LANGUAGE:CXX>:-Wnon-virtual-dtor>
                    $<$<COMPILE_LANGUAGE:CXX>:-Wold-style-cast> -Wconversion -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports -Wrestrict and -Wmaybe-uninitialized false positives inside std::string at
  # -O3 (GCC bugs 105329, 107138); clang builds (fuzz preset) keep the equivalent checks.
  add_compile_options(-Wno-restrict -Wno-maybe-uninitialized)
endif()
if(MBL_WERROR)
  add_compile_options(-Werror)
endif()
# x86-64-v2 (SSE4.1/4.2, POPCNT: every x86-64 CPU since 2009) makes the per-tick loops of the
# map, vision and camera about 10 % faster. It has no FMA, so results are bit-identical to a
# baseline x86-64 build. Configure with -DMBL_ARCH= for the compiler's default.
set(MBL_ARCH "x86-64-v2" CACHE STRING "-march= for x86-64 builds (empty: the compiler's default)")
if(MBL_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-march=${MBL_ARCH})
endif()
if(MBL_FUZZ)
  # Instrument every library for coverage; the fuzz targets themselves link libFuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MBL_TSAN)
  add_compile_options(-fsanitize=thread)
  add_link_options(-fsanitize=thread)
endif()
if(MBL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(GTest REQUIRED)
find_package(box2d CONFIG REQUIRED)
find_package(zstd CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(PNG REQUIRED)
if(MBL_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(GoogleTest)
enable_testing()
include(cmake/mbl.cmake)
mbl_find_opencv()  # defines OpenCV_LIBS / OpenCV_INCLUDE_DIRS

# Shipped data (tables, robots, worlds) is found relative to the source tree in tests.
set(MBL_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Other people's files (EyeSim worlds, micromouse mazes) that tests and benchmarks open: worlds/third_party/SOURCES.md.
set(MBL_THIRD_PARTY_DIR ${CMAKE_CURRENT_SOURCE_DIR}/worlds/third_party)

add_subdirectory(src/core)
add_subdirectory(src/robot)
add_subdirectory(src/sim)
add_subdirectory(src/perception)
add_subdirectory(src/record)
add_subdirectory(src/run)
add_subdirectory(src/ros2)
add_subdirectory(src/plan)
add_subdirectory(src/nav)
add_subdirectory(src/learn)
add_subdirectory(src/push)
add_subdirectory(src/console)
add_subdirectory(src/batch)
add_subdirectory(src/app)
if(MBL_BENCH)
  add_subdirectory(bench)
endif()
if(MBL_FUZZ)
  add_subdirectory(fuzz)
endif()

# A clone of this repository alone must build and pass: nothing may refer to files beside it.
add_test(NAME self_contained COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check-self-contained.sh)

include(cmake/install.cmake)
# The SDK as a user meets it: examples/hello-module built against an install of this build.
if(NOT MBL_TSAN AND NOT MBL_FUZZ)
  set(_sdk_flags "")
  if(MBL_SANITIZE)
    set(_sdk_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
  endif()
  add_test(NAME sdk_example COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test-sdk-example.sh ${CMAKE_BINARY_DIR}
                                    ${CMAKE_BINARY_DIR}/sdk-example ${CMAKE_BUILD_TYPE} "${_sdk_flags}")
  set_tests_properties(sdk_example PROPERTIES TIMEOUT 900)
endif()
# docs/extending.md followed step by step (it installs build/release: the release build's test).
if(CMAKE_BINARY_DIR STREQUAL "${CMAKE_CURRENT_SOURCE_DIR}/build/release")
  add_test(NAME tutorial COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test-tutorial.sh ${CMAKE_BINARY_DIR}/tutorial)
  set_tests_properties(tutorial PROPERTIES TIMEOUT 900)
endif()
