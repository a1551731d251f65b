#include "app/eval_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/report.h"
#include "batch/stats.h"
#include "core/file.h"

namespace mbl::app {
namespace {

std::string Series(const Point& p, bool scales) { return scales ? p.line + " x" + Cell(p.scale, "%g") : p.line; }

bool ManyScales(const std::vector<Point>& points) {
  for (const Point& p : points)
    if (p.scale != points.front().scale) return true;
  return false;
}

std::string Percent(double x) { return Cell(100 * x, "%.0f") + " %"; }

void Table(std::ostream& md, const Point& p) {
  md << "| scene | success | false | stuck | timed out | median time to goal (s) | median path (m) | collisions / run "
        "| pose error (m) | odometry error (m) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  const auto row = [&](const std::string& name, const Summary& s) {
    md << "| " << name << " | " << s.successes << "/" << s.runs << " | " << s.false_successes << " | " << s.stuck
       << " | " << s.timed_out << " | " << Cell(s.median_time, "%.1f") << " | " << Cell(s.median_path, "%.1f") << " | "
       << Cell(s.collisions_per_run, "%.2f") << " | " << Cell(s.median_belief_error, "%.3f") << " | "
       << Cell(s.median_odometry_error, "%.3f") << " |\n";
  };
  for (const SceneScore& scene : p.scenes) row(scene.name, Summarise(scene.runs));
  row("**overall**", p.Overall());
}

// Quartiles of `v` (sorted in place): min, q1, median, q3, max.
std::vector<double> FiveNumbers(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    const double i = q * static_cast<double>(v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(i));
    const size_t hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (i - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  return {v.front(), at(0.25), at(0.5), at(0.75), v.back()};
}

}  // namespace

void WriteEvalReport(const std::string& dir, const std::vector<Point>& points, int seeds, const ScheduleFacts& facts,
                     const std::string& json) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw InputError({dir, 0, 0}, "cannot create the report directory" + (ec ? ": " + ec.message() : ""));
  const bool scales = ManyScales(points);
  const std::vector<SceneScore>& scenes = points.front().scenes;
  const RunOptions& o = points.front().options;

  // The plots' data: a column (or block) per series.
  std::ostringstream success, collisions, times, tics;
  success << "scene";
  collisions << "scene";
  for (const Point& p : points) {
    success << "\t" << Series(p, scales);
    collisions << "\t" << Series(p, scales);
  }
  success << "\n";
  collisions << "\n";
  for (size_t s = 0; s < scenes.size(); ++s) {
    success << scenes[s].name;
    collisions << scenes[s].name;
    for (const Point& p : points) {
      const Summary sum = Summarise(p.scenes[s].runs);
      success << "\t" << 100 * sum.SuccessRate();
      collisions << "\t" << sum.collisions_per_run;
    }
    success << "\n";
    collisions << "\n";
    tics << (s ? ", " : "") << GnuplotString(scenes[s].name) << " " << s;
  }
  const double width = 0.8 / static_cast<double>(points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    times << "# " << Series(points[k], scales) << ": x min q1 median q3 max (s, successful runs)\n";
    for (size_t s = 0; s < scenes.size(); ++s) {
      std::vector<double> t;
      for (const RunResult& r : points[k].scenes[s].runs)
        if (TrueSuccess(r)) t.push_back(r.sim_time);
      if (t.empty()) continue;
      const double x = static_cast<double>(s) - 0.4 + width * (static_cast<double>(k) + 0.5);
      times << x;
      for (double v : FiveNumbers(t)) times << "\t" << v;
      times << "\n";
    }
    times << "\n\n";
  }
  WriteFileAtomically(dir + "/success.dat", success.str(), "plot data");
  WriteFileAtomically(dir + "/collisions.dat", collisions.str(), "plot data");
  WriteFileAtomically(dir + "/times.dat", times.str(), "plot data");

  const size_t n = points.size();
  const double plot_width = std::max(640.0, 90.0 * static_cast<double>(scenes.size()) + 260);
  std::ostringstream gp;
  gp << "# gnuplot report.gp (mbl eval --report): success.svg, times.svg, collisions.svg\n"
     << "set terminal svg size " << plot_width << ",440 dynamic font 'sans,11' noenhanced\n"
     << "set datafile separator '\\t'\nset key outside right top\nset grid ytics\n"
     << "set xtics rotate by -35 scale 0\nset bmargin 8\n"
     << "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n"
     << "set output 'success.svg'\nset title 'Success rate per scene (" << seeds << " seeds)'\n"
     << "set ylabel 'success (%)'\nset yrange [0:105]\n"
     << "plot for [i=2:" << n + 1 << "] 'success.dat' using i:xtic(1) title columnheader(i)\n"
     << "set output 'collisions.svg'\nset title 'Collisions per run'\nset ylabel 'collisions per run'\n"
     << "set yrange [0:1<*]\n"
     << "plot for [i=2:" << n + 1 << "] 'collisions.dat' using i:xtic(1) title columnheader(i)\n"
     << "set output 'times.svg'\nset title 'Time to the goal of successful runs (box: quartiles, bar: median, "
        "whiskers: "
        "min, max)'\n"
     << "set ylabel 'simulated s'\nset yrange [0:*]\nset xrange [-0.6:" << static_cast<double>(scenes.size()) - 0.4
     << "]\nset xtics (" << tics.str() << ")\nset boxwidth " << width * 0.9 << " absolute\n"
     << "set style fill solid 0.5 border -1\n";
  gp << "plot ";
  for (size_t k = 0; k < n; ++k) {
    gp << (k ? ", \\\n     " : "") << "'times.dat' index " << k << " using 1:3:2:6:5 with candlesticks whiskerbars lc "
       << k + 1 << " title " << GnuplotString(Series(points[k], scales)) << ", '' index " << k
       << " using 1:4:4:4:4 with candlesticks lc 'black' lw 2 notitle";
  }
  gp << "\n";
  WriteFileAtomically(dir + "/report.gp", gp.str(), "gnuplot script");
  const bool plotted = Gnuplot(dir, "report.gp");
  bool degraded = false;
  if (n > 1 && scales) {
    try {
      PlotDegradation(dir + "/degradation.svg", points);
      degraded = true;
    } catch (const InputError& e) {
      std::cerr << "warning: " << e.what() << "\n";
    }
  }

  // The summary.
  std::ostringstream md;
  md << "# Evaluation: " << (o.controller == "rules" ? "goal-module " + o.module : "controller " + o.controller) << ", "
     << scenes.size() << " scenes x " << seeds << " seeds\n\n"
     << "| | |\n|---|---|\n"
     << "| commit | `" << BuildCommit() << "` |\n"
     << "| command | `" << CommandLine() << "` |\n"
     << "| date | " << UtcNow() << " |\n"
     << "| success | " << SuccessMeaning(o) << " |\n"
     << "| time limit | " << Cell(o.time_limit, "%.0f") << " s simulated |\n"
     << "| noise | " << o.noise << " |\n";
  double job_sum = 0, longest = 0;
  for (double s : facts.job_s) job_sum += s, longest = std::max(longest, s);
  const int workers = facts.ranks * facts.threads;
  md << "| schedule | " << facts.ranks << (facts.ranks == 1 ? " rank" : " ranks") << " x " << facts.threads
     << (facts.threads == 1 ? " thread" : " threads") << ": " << facts.job_s.size() << " jobs";
  if (facts.resumed) md << " (" << facts.resumed << " from the results log)";
  md << ", " << Cell(facts.wall_s, "%.1f") << " s wall, " << Cell(job_sum, "%.1f") << " s of runs";
  if (!facts.resumed && facts.wall_s > 0) md << " (workers busy " << Percent(job_sum / (workers * facts.wall_s)) << ")";
  md << "; scheduling wait per job (mean / median / p95 / max) " << facts.waits << " |\n"
     << "| projected | these jobs handed out longest first (longest " << Cell(longest, "%.2f")
     << " s): efficiency at 64 workers " << Percent(batch::ScheduleEfficiency(facts.job_s, 64)) << ", at 1,024 "
     << Percent(batch::ScheduleEfficiency(facts.job_s, 1024));
  if (!facts.handle_s.empty() && !facts.job_s.empty()) {
    double handle = 0;
    for (double h : facts.handle_s) handle += h;
    handle /= static_cast<double>(facts.handle_s.size());
    // One rank 0 answers every result: at P ranks it has P results per mean run length to answer.
    const double mean_job = job_sum / static_cast<double>(facts.job_s.size());
    md << "; rank 0 took " << Cell(1e3 * handle, "%.3f") << " ms per result of another rank (mean): runs of this "
       << "mean length (" << Cell(mean_job, "%.2f") << " s) would keep it busy at " << Cell(mean_job / handle, "%.0f")
       << " ranks";
  }
  md << " |\n\n";
  for (const Point& p : points) {
    md << "## " << p.line << (scales || n > 1 ? ", noise x" + Cell(p.scale, "%g") : "") << "\n\n";
    Table(md, p);
    md << "\n";
  }
  if (plotted) {
    md << "![Success rate per scene](success.svg)\n\n![Time to the goal](times.svg)\n\n"
       << "![Collisions per run](collisions.svg)\n\n";
  }
  if (degraded) md << "![Success and time against the noise scale](degradation.svg)\n\n";
  md << "Data: `results.json` (what `--json` prints), `success.dat`, `times.dat`, `collisions.dat`; plots: `gnuplot "
        "report.gp`.\n";
  WriteFileAtomically(dir + "/summary.md", md.str(), "report");
  WriteFileAtomically(dir + "/results.json", json, "report");
}

void PlotDegradation(const std::string& path, const std::vector<Point>& points) {
  if (!path.ends_with(".svg")) throw InputError({"--plot", 0, 0}, "expected an .svg file name");
  const std::filesystem::path file(path);
  const std::string dir = file.has_parent_path() ? file.parent_path().string() : ".";
  const std::string stem = file.stem().string();
  std::vector<std::string> lines;
  for (const Point& p : points)
    if (std::find(lines.begin(), lines.end(), p.line) == lines.end()) lines.push_back(p.line);
  std::ostringstream data;
  for (const std::string& line : lines) {
    data << "# " << line << ": noise scale, success (%), median time to the goal (s; NaN: no success)\n";
    for (const Point& p : points) {
      if (p.line != line) continue;
      const Summary s = p.Overall();
      data << p.scale << "\t" << 100 * s.SuccessRate() << "\t"
           << (std::isfinite(s.median_time) ? Cell(s.median_time, "%.3f") : "NaN") << "\n";
    }
    data << "\n\n";
  }
  WriteFileAtomically(dir + "/" + stem + ".dat", data.str(), "plot data");
  std::ostringstream gp;
  gp << "# gnuplot " << stem << ".gp (mbl eval --plot)\n"
     << "set terminal svg size 980,400 dynamic font 'sans,11' noenhanced\n"
     << "set output " << GnuplotString(file.filename().string()) << "\n"
     << "set datafile separator '\\t'\nset grid\nset key bottom left\nset xlabel 'noise scale'\n"
     << "set multiplot layout 1,2 title "
     << GnuplotString("mbl eval: " + points.front().options.noise + " noise times the scale") << "\n"
     << "set ylabel 'success rate (%)'\nset yrange [0:105]\nplot ";
  for (size_t l = 0; l < lines.size(); ++l)
    gp << (l ? ", " : "") << GnuplotString(stem + ".dat") << " index " << l << " using 1:2 with linespoints lw 2 title "
       << GnuplotString(lines[l]);
  gp << "\nset ylabel 'median time to the goal (s, successful runs)'\nset yrange [0:*]\nplot ";
  for (size_t l = 0; l < lines.size(); ++l)
    gp << (l ? ", " : "") << GnuplotString(stem + ".dat") << " index " << l << " using 1:3 with linespoints lw 2 title "
       << GnuplotString(lines[l]);
  gp << "\nunset multiplot\n";
  WriteFileAtomically(dir + "/" + stem + ".gp", gp.str(), "gnuplot script");
  if (!Gnuplot(dir, stem + ".gp")) throw InputError({path, 0, 0}, "gnuplot could not draw the plot");
}

}  // namespace mbl::app
