# mbl_console: the operator console's server (DESIGN.md section 3): HTTP + WebSocket from
# civetweb (Debian's libcivetweb-dev) speaking the Foxglove WebSocket protocol v1, and the
# console's protocol (docs/console.md). The live and replay sessions that feed it are in src/app
# (cmd_console.cc), which has the run and recording glue.
find_path(MBL_CIVETWEB_INCLUDE civetweb.h REQUIRED)
find_library(MBL_CIVETWEB_LIBRARY civetweb REQUIRED)
add_library(mbl::civetweb INTERFACE IMPORTED GLOBAL)
target_include_directories(mbl::civetweb INTERFACE ${MBL_CIVETWEB_INCLUDE})
target_link_libraries(mbl::civetweb INTERFACE ${MBL_CIVETWEB_LIBRARY})

add_library(mbl_console
  foxglove_server.cc
  console_protocol.cc
)
target_include_directories(mbl_console PUBLIC ${PROJECT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
target_link_libraries(mbl_console PUBLIC mbl_core mbl_record nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE mbl::civetweb)

# The page served by default: the source tree's built web/ (npm run build).
set(MBL_WEB_DIST ${PROJECT_SOURCE_DIR}/web/dist CACHE PATH "The console's built web page (web/dist)")

# The server in process (civetweb's WebSocket client talks to it).
mbl_test(mbl_foxglove_server_test SOURCES test/foxglove_server_test.cc LIBS mbl_console mbl::civetweb)

# End to end: mbl console runs, a civetweb WebSocket client speaks the protocol to it.
mbl_test(mbl_console_test SOURCES test/console_test.cc LIBS mbl_console mbl::civetweb nlohmann_json::nlohmann_json mbl_record)
add_dependencies(mbl_console_test mbl)

# The web page end to end in a headless browser (web/test/e2e.mjs), when its packages are
# installed and chromium is there.
find_program(CHROMIUM chromium)
find_program(MBL_NODE node)
if(MBL_NODE AND CHROMIUM AND EXISTS ${PROJECT_SOURCE_DIR}/web/node_modules)
  add_test(NAME console_e2e
           COMMAND ${MBL_NODE} ${PROJECT_SOURCE_DIR}/web/test/e2e.mjs --mbl $<TARGET_FILE:mbl> --chromium ${CHROMIUM})
  set_tests_properties(console_e2e PROPERTIES TIMEOUT 600)
endif()
