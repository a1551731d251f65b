#include "plan/planner.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/file.h"
#include "core/yaml_input.h"

namespace mbl {

Recipe ParseRecipe(const std::string& text, const std::string& filename) {
  const auto error = [&](const YAML::Mark& m, const std::string& message) { return YamlError(filename, m, message); };
  const YAML::Node root = LoadYaml(text, filename);
  if (!root.IsMap() || !root["steps"] || !root["steps"].IsSequence()) {
    throw error(root.Mark(), "expected a map with a list 'steps:'");
  }
  Recipe recipe;
  recipe.source = filename;
  for (const YAML::Node& node : root["steps"]) {
    if (!node.IsMap()) throw error(node.Mark(), "expected a step: a map with 'module:'");
    RecipeStep step;
    step.line = node.Mark().line + 1;
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      const YAML::Node& value = item.second;
      try {
        if (key == "module") {
          step.module = value.as<std::string>();
          step.line = value.Mark().line + 1;
          step.column = value.Mark().column + 1;
        } else if (key == "on_failure") {
          const std::string v = value.as<std::string>();
          if (v == "abort")
            step.on_failure = OnFailure::kAbort;
          else if (v == "skip")
            step.on_failure = OnFailure::kSkip;
          else if (v == "retry")
            step.on_failure = OnFailure::kRetry;
          else
            throw error(value.Mark(), "expected on_failure: retry, skip or abort, got '" + v + "'");
        } else if (key == "retries") {
          step.retries = value.as<int>();
          if (step.retries < 0) throw error(value.Mark(), "expected retries >= 0");
        } else if (key == "time_limit_s") {
          step.time_limit = value.as<double>();
          if (!(*step.time_limit > 0)) throw error(value.Mark(), "expected time_limit_s > 0");
        } else {
          throw error(item.first.Mark(), "unknown step key '" + key + "' (module, on_failure, retries, time_limit_s)");
        }
      } catch (const YAML::Exception&) {
        throw error(value.Mark(), "bad value for '" + key + "'");
      }
    }
    if (step.module.empty()) throw error(node.Mark(), "expected 'module:' in the step");
    recipe.steps.push_back(std::move(step));
  }
  if (recipe.steps.empty()) throw error(root.Mark(), "the recipe has no steps");
  return recipe;
}

Recipe LoadRecipe(const std::string& path) { return ParseRecipe(ReadInputFile(path, "recipe"), path); }

Planner::Planner(Recipe recipe, Factory factory, WorldMemory memory, bool share)
    : recipe_(std::move(recipe)), factory_(std::move(factory)), known_(memory), share_(share) {
  memory_.world = std::move(memory);
  for (const RecipeStep& step : recipe_.steps) {
    if (!factory_(step, memory_))
      throw InputError({recipe_.source, step.line, step.column}, "unknown goal-module '" + step.module + "'");
  }
  result_.succeeded = true;
}

Command Planner::Tick(const SensorData& data) {
  if (status_ != ModuleStatus::kRunning) return Command{};
  if (!started_) {
    started_ = true;
    memory_.start = data.odometry;
    memory_.start_time = data.time;
  }
  if (!current_) {
    current_ = factory_(recipe_.steps[step_], memory_);
    outcome_ = {
        recipe_.steps[step_].module, attempt_, ModuleStatus::kRunning, FailReason::kNone, "", data.time, data.time};
  }
  last_.reset();
  Command command = current_->Tick(data);
  if (current_->Status() != ModuleStatus::kRunning) {
    EndAttempt(*current_, data.time);
    last_ = std::move(current_);
    command.v = command.omega = 0;  // the next module starts from rest
  }
  return command;
}

void Planner::EndAttempt(const GoalModule& module, double time) {
  module.Remember(known_);
  if (share_) memory_.world = known_;
  outcome_.status = module.Status();
  outcome_.reason = module.Reason();
  outcome_.reason_text = module.ReasonText();
  outcome_.end_time = time;
  result_.outcomes.push_back(outcome_);
  decisions_ += module.Decisions();
  const RecipeStep& step = recipe_.steps[step_];
  const int attempts = step.on_failure == OnFailure::kRetry ? 1 + step.retries : 1;
  if (module.Status() != ModuleStatus::kSucceeded && attempt_ < attempts) {
    ++attempt_;
    return;
  }
  if (module.Status() != ModuleStatus::kSucceeded && step.on_failure != OnFailure::kSkip) {
    result_.succeeded = false;
    status_ = ModuleStatus::kFailed;
    reason_ = module.Reason();
    reason_text_ = module.ReasonText();
    return;
  }
  attempt_ = 1;
  if (++step_ == recipe_.steps.size()) status_ = ModuleStatus::kSucceeded;
}

void Planner::Abort() {
  if (status_ != ModuleStatus::kRunning) return;
  if (current_) current_->Abort();
  status_ = ModuleStatus::kFailed;
  reason_ = FailReason::kAborted;
  reason_text_ = ReasonName(reason_);
  result_.succeeded = false;
}

void Planner::Describe(record::Frame& frame) const {
  if (const GoalModule* module = Current()) {
    frame.module = module->Name();
    module->Describe(frame);
  }
}

}  // namespace mbl
