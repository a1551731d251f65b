# mbl_push: the push application (A2), written only against the public SDK (include/mbl): the
# test push_uses_only_the_sdk keeps it so.
add_library(mbl_push push.cc sight.cc)
target_link_libraries(mbl_push PUBLIC mbl_run mbl_plan mbl_robot mbl_core)
mbl_test(push_sight_test SOURCES test/sight_test.cc LIBS mbl_push mbl_sim)
mbl_test(push_test SOURCES test/push_test.cc LIBS mbl_app)
