add_library(mbl_core
  action.cc
  background_job.cc
  error.cc
  file.cc
  jpeg.cc
  png.cc
  example_vocabulary.cc
  monitor.cc
  rule_table.cc
  selector.cc
  table_monitor.cc
)
# The SDK's public headers (include/mbl/, version.h generated) and, installed, the headers
# they include (include/mbl/private: not an API of their own; cmake/install.cmake).
target_include_directories(mbl_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                           $<INSTALL_INTERFACE:include> $<INSTALL_INTERFACE:include/mbl/private>)
find_package(Threads REQUIRED)
# libjpeg-turbo's TurboJPEG API (Debian: libturbojpeg0-dev), which ships no CMake config.
find_path(MBL_TURBOJPEG_INCLUDE turbojpeg.h REQUIRED)
find_library(MBL_TURBOJPEG turbojpeg REQUIRED)
target_include_directories(mbl_core PRIVATE ${MBL_TURBOJPEG_INCLUDE})
target_link_libraries(mbl_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads PRIVATE PNG::PNG ${MBL_TURBOJPEG})

mbl_test(mbl_core_test
  SOURCES test/background_job_test.cc test/shared_pool_test.cc test/file_test.cc test/monitor_test.cc test/rule_table_test.cc test/selector_test.cc test/table_monitor_test.cc test/png_test.cc test/jpeg_test.cc
  LIBS mbl_core PNG::PNG)
