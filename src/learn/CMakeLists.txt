# mbl_learn: the Q-learning trajectory learner, demonstrations, qtable.q files and the
# time-optimal limits (depends on robot only; see DESIGN.md section 3).
add_library(mbl_learn
  grid.cc
  kinematics.cc
  optimal.cc
  qtable.cc
  demo.cc
  qlearner.cc
  experiment.cc
)
target_link_libraries(mbl_learn PUBLIC mbl_robot)

# The learned driver plugs into navigation (src/nav's Driver interface); training in the
# simulator runs the navigation goal-module with tables/learning.mbt.
add_library(mbl_learn_nav learned_driver.cc sim_training.cc)
target_link_libraries(mbl_learn_nav PUBLIC mbl_learn mbl_nav mbl_sim)

mbl_test(mbl_learn_test
  SOURCES test/kinematics_test.cc test/optimal_test.cc test/qlearner_test.cc test/files_test.cc test/learned_driver_test.cc test/sim_training_test.cc
  LIBS mbl_learn mbl_learn_nav)
