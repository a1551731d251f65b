#pragma once
// `mbl eval --report DIR`: summary.md (the tables, with the commit, command, date and what the
// schedule cost) and gnuplot's plots of them (success rate, time to the goal, collisions per
// scene; success and time against the noise scale); `--plot FILE.svg` the last alone.
#include <string>
#include <vector>

#include "app/eval.h"

namespace mbl::app {

/// How the evaluation was run (for the report's schedule line).
struct ScheduleFacts {
  int ranks = 1, threads = 1;
  double wall_s = 0;             ///< the whole evaluation, this time
  std::vector<double> job_s;     ///< every job's run time, resumed ones included
  std::string waits;             ///< batch::DescribeWaits of the jobs run this time
  size_t resumed = 0;            ///< jobs taken from the results log
  std::vector<double> handle_s;  ///< rank 0's time per result from another rank (batch::Stats)
};

/// Writes DIR/summary.md, results.json (`json`: what --json prints), the plots' data, report.gp
/// and, when gnuplot runs, success.svg, times.svg, collisions.svg (and degradation.svg for more
/// than one line or scale). InputError when DIR cannot be made.
void WriteEvalReport(const std::string& dir, const std::vector<Point>& points, int seeds, const ScheduleFacts& facts,
                     const std::string& json);

/// Success rate and median time against the noise scale, one line per line, as an SVG at
/// `path` (gnuplot; its script and data beside it). InputError when gnuplot cannot make it.
void PlotDegradation(const std::string& path, const std::vector<Point>& points);

}  // namespace mbl::app
