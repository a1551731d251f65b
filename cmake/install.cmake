# `cmake --install`: MBL as an SDK (docs/extending.md). An outside project writes
#   find_package(mbl 0.1 REQUIRED)
#   target_link_libraries(my-mbl PRIVATE mbl::mbl)
# and gets MBL's libraries, the public headers (include/mbl/*.h) with the headers they include
# (include/mbl/private/, not an API of their own), and the `mbl` executable.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

configure_file(${PROJECT_SOURCE_DIR}/include/mbl/version.h.in ${PROJECT_BINARY_DIR}/include/mbl/version.h @ONLY)

# mbl::mbl: everything, the command line (mbl::Main) included.
add_library(mbl_sdk INTERFACE)
set_target_properties(mbl_sdk PROPERTIES EXPORT_NAME mbl)
target_link_libraries(mbl_sdk INTERFACE mbl_app)

set(MBL_LIBRARIES mbl_core mbl_robot mbl_sim mbl_perception mbl_record mbl_run mbl_plan mbl_nav mbl_push mbl_learn
    mbl_console mbl_batch mbl_ros2_messages mbl_ros2 mbl_app mbl_sdk)
install(TARGETS ${MBL_LIBRARIES} EXPORT mblTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS mbl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/mbl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/mbl/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mbl)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mbl/private
        FILES_MATCHING PATTERN "*.h" PATTERN "test" EXCLUDE)

set(MBL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mbl)
install(EXPORT mblTargets NAMESPACE mbl:: DESTINATION ${MBL_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mblConfig.cmake.in ${PROJECT_BINARY_DIR}/mblConfig.cmake
                              INSTALL_DESTINATION ${MBL_CMAKE_DIR})
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mblConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mblConfig.cmake ${PROJECT_BINARY_DIR}/mblConfigVersion.cmake
        DESTINATION ${MBL_CMAKE_DIR})
