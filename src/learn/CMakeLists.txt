# mbl_learn: the Q-learning trajectory learner, demonstrations, qtable.q files, the time-optimal
# limits and the drivers that use them (depends on robot and perception only; DESIGN.md
# section 3). Drivers keep the driving contract of robot/driving.h.
add_library(mbl_learn
  grid.cc
  kinematics.cc
  optimal.cc
  qtable.cc
  demo.cc
  qlearner.cc
  experiment.cc
  learned_driver.cc
  learning_driver.cc
)
target_link_libraries(mbl_learn PUBLIC mbl_robot mbl_perception)

mbl_test(mbl_learn_test
  SOURCES test/kinematics_test.cc test/optimal_test.cc test/qlearner_test.cc test/files_test.cc test/learned_driver_test.cc
  LIBS mbl_learn)
