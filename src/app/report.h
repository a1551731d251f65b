#pragma once
// What the reports of `mbl eval --report` and `mbl learn experiment` have in common: medians,
// numbers as JSON, where a result came from (commit, command line, date), and gnuplot.
#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>
#include <set>
#include <string>
#include <vector>

namespace mbl::app {

/// Median of `v`; NaN when empty.
double Median(std::vector<double> v);
/// `x` as JSON; null when not finite.
nlohmann::json JsonNumber(double x);

/// Every option of `cmd` that was given, but those named in `except` (output and parallelism):
/// {"--seeds": ["10"], "SCENE": [...]}, what a results log's header keeps of a batch.
nlohmann::json GivenOptions(const CLI::App& cmd, const std::set<std::string>& except);

/// The command line this process was started with, as a shell would take it ("mbl eval ...").
const std::string& CommandLine();
/// Main sets it.
void SetCommandLine(int argc, char** argv);
/// The commit MBL was built from (git describe: "1591eb9", "1591eb9-dirty"; "unknown" outside git).
const char* BuildCommit();
/// Now in UTC, "2026-12-24 16:05 UTC" (reports only: never a result).
std::string UtcNow();

/// Runs `gnuplot SCRIPT` in `dir` (stderr to dir/gnuplot.log); false, with a warning on stderr
/// naming the script, when gnuplot fails or is missing.
bool Gnuplot(const std::string& dir, const std::string& script);
/// `text` quoted for a gnuplot string (single quotes).
std::string GnuplotString(const std::string& text);

}  // namespace mbl::app
