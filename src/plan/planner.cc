#include "plan/planner.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/file.h"

namespace mbl {

const char* StatusName(ModuleStatus status) {
  switch (status) {
    case ModuleStatus::kRunning: return "running";
    case ModuleStatus::kSucceeded: return "succeeded";
    case ModuleStatus::kFailed: return "failed";
  }
  return "?";
}

const char* ReasonName(FailReason reason) {
  switch (reason) {
    case FailReason::kNone: return "";
    case FailReason::kStuck: return "stuck";
    case FailReason::kTimedOut: return "timed_out";
    case FailReason::kAborted: return "aborted";
  }
  return "?";
}

Recipe ParseRecipe(const std::string& text, const std::string& filename) {
  const auto error = [&](const YAML::Mark& m, const std::string& message) {
    return InputError({filename, m.line + 1, m.column + 1}, message);
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw error(e.mark, "invalid YAML: " + e.msg);
  }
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
          if (v == "abort") step.on_failure = OnFailure::kAbort;
          else if (v == "skip") step.on_failure = OnFailure::kSkip;
          else if (v == "retry") step.on_failure = OnFailure::kRetry;
          else throw error(value.Mark(), "expected on_failure: retry, skip or abort, got '" + v + "'");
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

Recipe LoadRecipe(const std::string& path) {
  return ParseRecipe(ReadInputFile(path, "recipe"), path);
}

PlanResult Planner::Run(Robot& robot) {
  for (const RecipeStep& step : recipe_.steps) {
    if (!factory_(step)) throw InputError({recipe_.source, step.line, step.column}, "unknown goal-module '" + step.module + "'");
  }
  PlanResult result;
  result.succeeded = true;
  SensorData data = robot.Sense();
  for (const RecipeStep& step : recipe_.steps) {
    const int attempts = step.on_failure == OnFailure::kRetry ? 1 + step.retries : 1;
    ModuleStatus last = ModuleStatus::kFailed;
    for (int attempt = 1; attempt <= attempts; ++attempt) {
      std::unique_ptr<GoalModule> module = factory_(step);
      StepOutcome outcome{step.module, attempt, ModuleStatus::kRunning, FailReason::kNone, data.time, data.time};
      while (module->Status() == ModuleStatus::kRunning) {
        const Command command = module->Tick(data);
        robot.Act(command);
        if (observer_) observer_(*module, data, command);
        if (module->Status() != ModuleStatus::kRunning) break;
        data = robot.Sense();
      }
      robot.Act(Command{});  // hand over at rest
      outcome.status = module->Status();
      outcome.reason = module->Reason();
      outcome.end_time = data.time;
      result.outcomes.push_back(outcome);
      last = outcome.status;
      data = robot.Sense();
      if (last == ModuleStatus::kSucceeded) break;
    }
    if (last != ModuleStatus::kSucceeded && step.on_failure != OnFailure::kSkip) {
      result.succeeded = false;
      break;
    }
  }
  return result;
}

}  // namespace mbl
