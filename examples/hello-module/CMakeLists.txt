# hello-module: a project of its own on MBL's installed SDK (docs/extending.md). Build it with
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<where MBL is installed> && cmake --build build
#   ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(hello-module LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(mbl 0.1 REQUIRED)

# MBL's whole command line, with the posts vocabulary and the visit_posts goal-module added.
add_executable(hello-mbl hello.cc)
target_link_libraries(hello-mbl PRIVATE mbl::mbl)
target_compile_options(hello-mbl PRIVATE -Wall -Wextra -Werror)

enable_testing()
# The table is valid for the module's vocabulary, and the module is listed.
add_test(NAME table_checks COMMAND hello-mbl check ${CMAKE_CURRENT_SOURCE_DIR}/posts.mbt --module visit_posts)
add_test(NAME module_listed COMMAND hello-mbl modules)
# The installed package's version is the command line's (and the one recordings name).
add_test(NAME version_agrees COMMAND hello-mbl --version)
set_tests_properties(version_agrees PROPERTIES PASS_REGULAR_EXPRESSION "^${mbl_VERSION}")
set_tests_properties(module_listed PROPERTIES PASS_REGULAR_EXPRESSION "visit_posts +posts")
# A two-step plan of the module's goal-modules succeeds.
add_test(NAME tour_plan COMMAND hello-mbl plan ${CMAKE_CURRENT_SOURCE_DIR}/tour.yaml ${CMAKE_CURRENT_SOURCE_DIR}/posts.sim
                                --rules ${CMAKE_CURRENT_SOURCE_DIR}/posts.mbt)
# A plan's steps in two vocabularies: --rules is the first step's table, the navigation step
# runs on its own (and starts from the world memory the first step left).
add_test(NAME mixed_plan COMMAND hello-mbl plan ${CMAKE_CURRENT_SOURCE_DIR}/mixed.yaml
                                 ${CMAKE_CURRENT_SOURCE_DIR}/posts.sim --rules ${CMAKE_CURRENT_SOURCE_DIR}/posts.mbt)
set_tests_properties(mixed_plan PROPERTIES PASS_REGULAR_EXPRESSION "return_to_start[^\n]*succeeded")
# The live console runs the module (a second, then it stops).
add_test(NAME console_runs COMMAND hello-mbl console ${CMAKE_CURRENT_SOURCE_DIR}/posts.sim --module visit_posts
                                   --rules ${CMAKE_CURRENT_SOURCE_DIR}/posts.mbt --speed max --exit-after 1 --port 0)
set_tests_properties(console_runs PROPERTIES PASS_REGULAR_EXPRESSION "run succeeded")
# Without the blue post the module fails, with a reason of its own.
add_test(NAME reports_its_own_failure
         COMMAND hello-mbl run ${CMAKE_CURRENT_SOURCE_DIR}/posts-no-blue.sim --module visit_posts
                 --rules ${CMAKE_CURRENT_SOURCE_DIR}/posts.mbt --json)
set_tests_properties(reports_its_own_failure PROPERTIES PASS_REGULAR_EXPRESSION "\"reason\": \"post_not_found\"")
# The robot visits the three posts in order: it says so, and the recording's ground truth agrees.
add_test(NAME visits_the_posts_in_order
         COMMAND ${CMAKE_COMMAND} -DMBL=$<TARGET_FILE:hello-mbl> -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/visit_test.cmake)
