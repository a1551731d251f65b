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
target_include_directories(mbl_console PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
find_package(Threads REQUIRED)
target_link_libraries(mbl_console PUBLIC mbl_core mbl_record nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE mbl::civetweb)

# The page served by default: the source tree's built web/ (npm run build). Built with mbl when
# web/node_modules is there (scripts/build.sh runs npm ci), again whenever a source changes.
set(MBL_WEB_DIST ${PROJECT_SOURCE_DIR}/web/dist CACHE PATH "The console's built web page (web/dist)")
find_program(MBL_NODE node)
set(_web ${PROJECT_SOURCE_DIR}/web)
if(MBL_NODE AND EXISTS ${_web}/node_modules)
  file(GLOB _web_sources CONFIGURE_DEPENDS ${_web}/src/*.ts ${_web}/static/*)
  add_custom_command(OUTPUT ${_web}/dist/app.js ${_web}/dist/index.html ${_web}/dist/app.css
                     COMMAND ${MBL_NODE} ${_web}/build.mjs
                     DEPENDS ${_web_sources} ${_web}/build.mjs ${_web}/package-lock.json
                     COMMENT "Building the console page (web/dist)")
  add_custom_target(mbl_web ALL DEPENDS ${_web}/dist/app.js)
  # The page's strict type check and the unit tests of its pure functions.
  add_test(NAME web_typecheck COMMAND ${MBL_NODE} ${_web}/node_modules/typescript/bin/tsc --noEmit -p ${_web})
  add_test(NAME web_unit COMMAND ${MBL_NODE} ${_web}/test/unit.mjs)
endif()

# The server in process (civetweb's WebSocket client talks to it).
mbl_test(mbl_foxglove_server_test SOURCES test/foxglove_server_test.cc LIBS mbl_console mbl::civetweb)

# End to end: mbl console runs, a civetweb WebSocket client speaks the protocol to it.
mbl_test(mbl_console_test SOURCES test/console_test.cc LIBS mbl_console mbl::civetweb nlohmann_json::nlohmann_json mbl_record)
add_dependencies(mbl_console_test mbl)

# The web page end to end in a headless browser (web/test/e2e.mjs), when its packages are
# installed and chromium is there.
find_program(CHROMIUM chromium)
if(MBL_NODE AND CHROMIUM AND EXISTS ${_web}/node_modules)
  add_test(NAME console_e2e COMMAND ${MBL_NODE} ${_web}/test/e2e.mjs --mbl $<TARGET_FILE:mbl> --chromium ${CHROMIUM})
  # 77: chromium or the built page missing (the test says which).
  set_tests_properties(console_e2e PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
