# mbl_perception: vision, spatial map, thread (see DESIGN.md section 3). Depends on robot only.
add_library(mbl_perception
  blur.cc
  canny.cc
  map_image.cc
  perception.cc
  spatial_map.cc
  thread.cc
  vision.cc
)
target_include_directories(mbl_perception PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
target_link_libraries(mbl_perception PUBLIC mbl_robot mbl::opencv)

mbl_test(perception_test
  SOURCES test/blur_test.cc test/canny_test.cc test/spatial_map_test.cc test/vision_test.cc test/thread_test.cc
  LIBS mbl_perception)

# End to end with the simulator (tests may use it; the library may not).
mbl_test(perception_sim_test SOURCES test/perception_sim_test.cc LIBS mbl_perception mbl_sim)
mbl_test(perception_alloc_test SOURCES test/alloc_test.cc LIBS mbl_perception)
