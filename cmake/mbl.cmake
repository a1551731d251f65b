# mbl_test(NAME SOURCES... LIBS ...): a GoogleTest binary next to the code it tests.
# Tests get MBL_SOURCE_DIR and MBL_THIRD_PARTY_DIR defined so they can open shipped and third-party files.
function(mbl_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MBL_SOURCE_DIR="${MBL_SOURCE_DIR}" MBL_THIRD_PARTY_DIR="${MBL_THIRD_PARTY_DIR}"
    MBL_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# OpenCV from Debian's per-module -dev packages (libopencv-{core,imgproc}-dev), which
# ship no OpenCVConfig.cmake (only the libopencv-dev meta package does, with ~190 packages).
# Defines the imported target mbl::opencv and sets OpenCV_LIBS / OpenCV_INCLUDE_DIRS to it.
function(mbl_find_opencv)
  find_path(MBL_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  add_library(mbl::opencv INTERFACE IMPORTED GLOBAL)
  target_include_directories(mbl::opencv INTERFACE ${MBL_OPENCV_INCLUDE})
  foreach(module core imgproc)
    find_library(MBL_OPENCV_${module} opencv_${module} REQUIRED)
    target_link_libraries(mbl::opencv INTERFACE ${MBL_OPENCV_${module}})
  endforeach()
  set(OpenCV_LIBS mbl::opencv PARENT_SCOPE)
  set(OpenCV_INCLUDE_DIRS ${MBL_OPENCV_INCLUDE} PARENT_SCOPE)
endfunction()
