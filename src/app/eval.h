#pragma once
// An evaluation's runs and their scores: `mbl eval` runs them (on threads or MPI ranks,
// cmd_eval.cc), writes them to a results log and a report (eval_report.h), and `mbl eval
// compare` reads them back from two logs.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/run_scene.h"
#include "core/error.h"

namespace mbl::app {

/// A success is the module's own success report AND what the ground truth says.
bool TrueSuccess(const RunResult& r);
/// A reported success the ground truth denies.
bool FalseSuccess(const RunResult& r);

struct Summary {
  int runs = 0, successes = 0, false_successes = 0, stuck = 0, timed_out = 0;
  double median_time = 0, median_path = 0, median_path_all = 0, collisions_per_run = 0;
  double median_belief_error = 0, median_odometry_error = 0;  // m, at the end of every run
  int64_t collisions = 0;
  double SuccessRate() const { return runs ? static_cast<double>(successes) / runs : 0.0; }
};
Summary Summarise(const std::vector<RunResult>& runs);
nlohmann::json SummaryJson(const Summary& s);

/// A run as `eval --json`'s runs_detail has it (no wall time: the JSON is the same on any machine).
nlohmann::json RunJson(const RunResult& r);
/// A run as its results-log record: every field, so that RunFromRecord gives it back exactly.
nlohmann::json RunRecord(const RunResult& r);
/// InputError at `where` when `record` is not a RunRecord.
RunResult RunFromRecord(const nlohmann::json& record, const SourceLocation& where);

struct SceneScore {
  std::string name;
  std::string file;
  std::vector<RunResult> runs;  ///< by seed, 1..N
};

/// One table of the evaluation: a line (a controller, or the rules controller with a driver) at
/// one noise scale, over every scene.
struct Point {
  std::string line;
  double scale = 1;
  RunOptions options;
  std::vector<SceneScore> scenes;
  Summary Overall() const;
};

/// What a success is, for the table's heading and the JSON.
std::string SuccessMeaning(const RunOptions& o);

/// `x` formatted with `format`, "-" when not finite.
std::string Cell(double x, const char* format);

}  // namespace mbl::app
