#include "app/eval.h"

#include <cmath>
#include <cstdio>

#include "app/commands.h"
#include "app/report.h"

namespace mbl::app {

bool TrueSuccess(const RunResult& r) { return r.status == ModuleStatus::kSucceeded && r.truly_done.value_or(false); }
bool FalseSuccess(const RunResult& r) { return r.status == ModuleStatus::kSucceeded && !TrueSuccess(r); }

Summary Summarise(const std::vector<RunResult>& runs) {
  Summary s;
  std::vector<double> times, paths, all_paths, belief_errors, odometry_errors;
  for (const RunResult& r : runs) {
    ++s.runs;
    if (r.belief_error >= 0) belief_errors.push_back(r.belief_error);
    if (r.odometry_error >= 0) odometry_errors.push_back(r.odometry_error);
    s.collisions += r.collisions;
    all_paths.push_back(r.path_length);
    if (TrueSuccess(r)) {
      ++s.successes;
      times.push_back(r.sim_time);
      paths.push_back(r.path_length);
    }
    if (FalseSuccess(r)) ++s.false_successes;
    if (r.reason == FailReason::kStuck) ++s.stuck;
    if (r.reason == FailReason::kTimedOut) ++s.timed_out;
  }
  s.median_time = Median(times);
  s.median_path = Median(paths);
  s.median_path_all = Median(all_paths);
  s.median_belief_error = Median(belief_errors);
  s.median_odometry_error = Median(odometry_errors);
  s.collisions_per_run = s.runs ? static_cast<double>(s.collisions) / s.runs : 0.0;
  return s;
}

nlohmann::json SummaryJson(const Summary& s) {
  return {{"runs", s.runs},
          {"successes", s.successes},
          {"success_rate", s.SuccessRate()},
          {"false_successes", s.false_successes},
          {"stuck", s.stuck},
          {"timed_out", s.timed_out},
          {"median_time_to_goal_s", JsonNumber(s.median_time)},
          {"median_path_length_m", JsonNumber(s.median_path)},
          {"median_path_length_all_runs_m", JsonNumber(s.median_path_all)},
          {"median_belief_error_m", JsonNumber(s.median_belief_error)},
          {"median_odometry_error_m", JsonNumber(s.median_odometry_error)},
          {"collisions", s.collisions},
          {"collisions_per_run", s.collisions_per_run}};
}

nlohmann::json RunJson(const RunResult& r) {
  nlohmann::json j = RunResultFields(r);
  j.erase("wall_time_s");
  j["success"] = TrueSuccess(r);
  j["false_success"] = FalseSuccess(r);
  return j;
}

nlohmann::json RunRecord(const RunResult& r) {
  nlohmann::json j = RunResultFields(r);
  j["fail_reason"] = ReasonName(r.reason);  // "reason" may be the module's own word for kOther
  j["truly_done"] = r.truly_done ? nlohmann::json(*r.truly_done) : nlohmann::json(nullptr);
  j["success"] = TrueSuccess(r);
  return j;
}

RunResult RunFromRecord(const nlohmann::json& j, const SourceLocation& where) {
  const auto fail = [&](const std::string& what) -> RunResult {
    throw InputError(where, "expected a run's result: " + what);
  };
  if (!j.is_object()) return fail("an object");
  const auto text = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_string()) fail(std::string("\"") + key + "\" as text");
    return j[key].get<std::string>();
  };
  const auto number = [&](const char* key, double none) {
    if (!j.contains(key)) fail(std::string("\"") + key + "\"");
    if (j[key].is_null()) return none;
    if (!j[key].is_number()) fail(std::string("\"") + key + "\" as a number");
    return j[key].get<double>();
  };
  const auto integer = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number_integer()) fail(std::string("\"") + key + "\" as an integer");
    return j[key].get<int64_t>();
  };
  RunResult r;
  const std::string status = text("status"), reason = text("fail_reason");
  bool known = false;
  for (ModuleStatus s : {ModuleStatus::kRunning, ModuleStatus::kSucceeded, ModuleStatus::kFailed})
    if (status == StatusName(s)) r.status = s, known = true;
  if (!known) fail("a status, got '" + status + "'");
  known = false;
  for (FailReason f :
       {FailReason::kNone, FailReason::kStuck, FailReason::kTimedOut, FailReason::kAborted, FailReason::kOther})
    if (reason == ReasonName(f)) r.reason = f, known = true;
  if (!known) fail("a fail_reason, got '" + reason + "'");
  r.reason_text = text("reason");
  r.sim_time = number("sim_time_s", 0);
  r.wall_time = number("wall_time_s", 0);
  r.path_length = number("path_length_m", 0);
  r.collisions = integer("collisions");
  r.decisions = integer("decisions");
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) fail("\"seed\" as a number 0 or above");
  r.seed = j["seed"].get<uint64_t>();
  r.odometry_error = number("odometry_error_m", -1);
  r.belief_error = number("belief_error_m", -1);
  r.goal_distance = number("ground_truth_goal_distance_m", -1);
  r.box_target_distance = number("ground_truth_box_target_distance_m", -1);
  if (!j.contains("truly_done") || !(j["truly_done"].is_null() || j["truly_done"].is_boolean()))
    fail("\"truly_done\" as true, false or null");
  if (j["truly_done"].is_boolean()) r.truly_done = j["truly_done"].get<bool>();
  return r;
}

Summary Point::Overall() const {
  std::vector<RunResult> all;
  for (const SceneScore& s : scenes) all.insert(all.end(), s.runs.begin(), s.runs.end());
  return Summarise(all);
}

std::string SuccessMeaning(const RunOptions& o) {
  if (o.controller == "rules" && RunModuleType(o).truth == SuccessTruth::kBoxAtTarget) {
    return "reported AND the box truly inside the target zone";
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "reported AND truly within %.1f m of the goal", kGoalRadius);
  return buf;
}

std::string Cell(double x, const char* format) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

}  // namespace mbl::app
