#pragma once
// The console's Q window (docs/console.md): every state of a Q-table with its value, best action
// and where that action leads, and while learning, where the robot is in the table now and the
// path the greedy policy expects from there.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "learn/learning_driver.h"
#include "learn/qlearner.h"
#include "learn/qtable.h"

namespace mbl::app {

/// `file`: the table's file; `learner`: set while learning; `now`: the learning driver's step.
nlohmann::json QWindowJson(const learn::QTable& table, const std::string& file, const learn::QLearner* learner,
                           const learn::LearningDriver::Current& now);

}  // namespace mbl::app
