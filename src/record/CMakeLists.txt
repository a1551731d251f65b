# mbl_record: frames, the MCAP writer and reader (DESIGN.md section 3). Depends on core, robot,
# perception; the glue from a navigation run to frames lives in src/app.
add_library(mbl_record
  frame.cc
  frame_reader.cc
  mcap_reader.cc
  mcap_writer.cc
  query.cc
  recorder.cc
  ros2_image.cc
  trace.cc
)
target_include_directories(mbl_record PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
target_link_libraries(mbl_record PUBLIC mbl_core mbl_robot mbl_perception nlohmann_json::nlohmann_json
                      Threads::Threads mbl::opencv PRIVATE zstd::libzstd_shared ZLIB::ZLIB)

mbl_test(record_test SOURCES test/mcap_test.cc test/frame_test.cc test/query_test.cc test/ros2_image_test.cc
         test/web_types_test.cc LIBS mbl_record)

# Conformance with the reference TypeScript implementation (@mcap/core), when its packages are
# installed (`npm ci` in tools/mcap-check; scripts/build.sh does it).
find_program(MBL_NODE node)
set(MBL_MCAP_CHECK ${PROJECT_SOURCE_DIR}/tools/mcap-check)
if(MBL_NODE AND EXISTS ${MBL_MCAP_CHECK}/node_modules/@mcap/core)
  add_executable(mcap_conformance_tool test/conformance_tool.cc)
  target_link_libraries(mcap_conformance_tool PRIVATE mbl_record)
  add_test(NAME mcap_conformance
           COMMAND ${CMAKE_COMMAND} -E env MBL_NODE=${MBL_NODE} MBL_MCAP_CHECK=${MBL_MCAP_CHECK}
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/test/conformance.sh $<TARGET_FILE:mcap_conformance_tool>
                   ${CMAKE_CURRENT_BINARY_DIR}/conformance)
endif()
