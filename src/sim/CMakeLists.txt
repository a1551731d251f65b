# mbl_sim: see DESIGN.md section 3. Each part adds its sources with target_sources below.
add_library(mbl_sim)
target_include_directories(mbl_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(mbl_sim PUBLIC mbl_robot)

# --- Scene and robot loaders (.maz, .wld, .sim, micromouse .txt, built-in files) ---
target_sources(mbl_sim PRIVATE
  builtin_files.cc
  maz_file.cc
  micromouse_file.cc
  scene_build.cc
  scene_loader.cc
  sim_file.cc
  wld_file.cc
  world_info.cc
  world_svg.cc
)
# Shipped files compiled in (builtin_files.h); regenerated when one of them changes.
set(MBL_BUILTIN_FILES worlds/default.sim worlds/warehouse.maz robots/s4y.robi robots/s4y-ros2.yaml
    tables/navigation.mbt tables/navigation.yaml tables/driver.q tables/learning.mbt tables/learning.yaml
    tables/push.mbt tables/push-naive.mbt)
set(_builtin_entries "")
foreach(_file IN LISTS MBL_BUILTIN_FILES)
  file(READ ${PROJECT_SOURCE_DIR}/${_file} _text)
  string(APPEND _builtin_entries "{\"${_file}\", R\"mbl_builtin(${_text})mbl_builtin\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${_file})
endforeach()
set(_builtin_inc ${CMAKE_CURRENT_BINARY_DIR}/builtin_files.inc)
set(_builtin_old "")
if(EXISTS ${_builtin_inc})
  file(READ ${_builtin_inc} _builtin_old)
endif()
if(NOT _builtin_old STREQUAL _builtin_entries)  # rewrite only on change: no needless rebuilds
  file(WRITE ${_builtin_inc} "${_builtin_entries}")
endif()
mbl_test(scene_loader_test SOURCES test/scene_loader_test.cc test/maz_file_test.cc test/wld_file_test.cc
         test/micromouse_file_test.cc test/sim_file_test.cc test/world_info_test.cc LIBS mbl_sim)
# --- end of scene and robot loaders ---

# --- Physics, sensors, camera, simulated robot ---
target_sources(mbl_sim PRIVATE
  camera.cc
  noise.cc
  physics.cc
  raycast.cc
  sim_robot.cc
)
target_link_libraries(mbl_sim PRIVATE box2d::box2d yaml-cpp)
mbl_test(physics_test SOURCES test/raycast_test.cc test/camera_test.cc test/physics_test.cc
         test/sim_robot_test.cc test/noise_test.cc LIBS mbl_sim mbl_run)  # mbl_run: the pacer, for speed-independence
# Scenes at and past the limits, driven with perception (mbl_perception depends on robot only).
mbl_test(scene_limits_test SOURCES test/scene_limits_test.cc LIBS mbl_sim mbl_perception)
# --- end of physics, sensors, camera ---
