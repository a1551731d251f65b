// `mbl eval SCENE... [--seeds N]`: runs the goal-module (or a baseline) on every scene x seed
// and scores it with ground truth: a success is the module's own success report AND what its
// type's SuccessTruth checks (find_goal: the robot truly within kGoalRadius of a goal; push_box:
// the box truly inside the target zone); a reported success the truth denies is a false success.
// Exit 0 after a complete evaluation, 2 on bad input.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/run_scene.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "core/file.h"

namespace mbl::app {
namespace {

struct SceneScore {
  std::string name;
  std::string file;
  std::vector<RunResult> runs;  // by seed, 1..N
};

bool TrueSuccess(const RunResult& r) { return r.status == ModuleStatus::kSucceeded && r.truly_done.value_or(false); }
bool FalseSuccess(const RunResult& r) { return r.status == ModuleStatus::kSucceeded && !TrueSuccess(r); }

// Median of `v`; NaN (null in JSON) when empty.
double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

struct Summary {
  int runs = 0, successes = 0, false_successes = 0, stuck = 0, timed_out = 0;
  double median_time = 0, median_path = 0, median_path_all = 0, collisions_per_run = 0;
  double median_belief_error = 0, median_odometry_error = 0;  // m, at the end of every run
  int64_t collisions = 0;
  double SuccessRate() const { return runs ? static_cast<double>(successes) / runs : 0.0; }
};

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

nlohmann::json RunJson(const RunResult& r) {
  nlohmann::json j = RunResultFields(r);
  j["success"] = TrueSuccess(r);
  j["false_success"] = FalseSuccess(r);
  return j;
}

nlohmann::json SummaryJson(const Summary& s) {
  return {{"runs", s.runs},
          {"successes", s.successes},
          {"success_rate", s.SuccessRate()},
          {"false_successes", s.false_successes},
          {"stuck", s.stuck},
          {"timed_out", s.timed_out},
          {"median_time_to_goal_s", Number(s.median_time)},
          {"median_path_length_m", Number(s.median_path)},
          {"median_path_length_all_runs_m", Number(s.median_path_all)},
          {"median_belief_error_m", Number(s.median_belief_error)},
          {"median_odometry_error_m", Number(s.median_odometry_error)},
          {"collisions", s.collisions},
          {"collisions_per_run", s.collisions_per_run}};
}

std::string Cell(double x, const char* format) {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

// What a success is, for the table's heading and the JSON.
std::string SuccessMeaning(const RunOptions& o) {
  if (o.controller == "rules" && RunModuleType(o).truth == SuccessTruth::kBoxAtTarget) {
    return "reported AND the box truly inside the target zone";
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "reported AND truly within %.1f m of the goal", kGoalRadius);
  return buf;
}

void PrintTable(const std::vector<SceneScore>& scenes, const Summary& overall, const RunOptions& o, int seeds) {
  std::printf("%s %s, %d seeds, time limit %.0f s; success = %s\n", o.controller == "rules" ? "module" : "controller",
              o.controller == "rules" ? o.module.c_str() : o.controller.c_str(), seeds, o.time_limit,
              SuccessMeaning(o).c_str());
  std::printf("pose_err / odo_err: median m from the believed / odometry position to the true one at the end\n");
  std::printf("%-24s %8s %6s %6s %6s %9s %9s %10s %9s %9s\n", "scene", "success", "false", "stuck", "t/out", "median_t",
              "median_m", "coll/run", "pose_err", "odo_err");
  const auto row = [](const std::string& name, const Summary& s) {
    std::printf("%-24s %3d/%-3d  %6d %6d %6d %9s %9s %10s %9s %9s\n", name.c_str(), s.successes, s.runs,
                s.false_successes, s.stuck, s.timed_out, Cell(s.median_time, "%.1f").c_str(),
                Cell(s.median_path, "%.1f").c_str(), Cell(s.collisions_per_run, "%.2f").c_str(),
                Cell(s.median_belief_error, "%.3f").c_str(), Cell(s.median_odometry_error, "%.3f").c_str());
  };
  for (const SceneScore& scene : scenes) row(scene.name, Summarise(scene.runs));
  row("overall", overall);
  std::printf("overall success rate %.1f%%, %d false successes\n", 100.0 * overall.SuccessRate(),
              overall.false_successes);
}

// Every scene x seed with `options`, `jobs` at a time; results by scene, then seed.
std::vector<SceneScore> Evaluate(const std::vector<WorldModel>& worlds, const std::vector<std::string>& files,
                                 const RunOptions& options, int seeds, int jobs) {
  std::vector<SceneScore> scores(worlds.size());
  for (size_t i = 0; i < worlds.size(); ++i) {
    scores[i].name = worlds[i].name;
    scores[i].file = files[i];
    scores[i].runs.resize(static_cast<size_t>(seeds));
  }
  // Work items (scene, seed) shared by `jobs` threads; results land in fixed slots.
  const size_t total = worlds.size() * static_cast<size_t>(seeds);
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (size_t k; (k = next++) < total;) {
      const size_t scene = k / static_cast<size_t>(seeds);
      const size_t seed = k % static_cast<size_t>(seeds);
      RunOptions run = options;
      run.seed = seed + 1;
      run.progress = false;
      try {
        scores[scene].runs[seed] = RunScene(worlds[scene], run);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < jobs; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return scores;
}

// A line of the degradation table: a controller, or the rules controller with a driver.
struct Line {
  std::string name;  // as given: learned | cautious | wall-follower | random-walk
  RunOptions options;
};

Line MakeLine(const std::string& name, const RunOptions& base) {
  Line line{name, base};
  if (name == "learned" || name == "cautious") {
    line.options.controller = "rules";
    line.options.driver = name;
  } else if (name == "wall-follower" || name == "random-walk") {
    line.options.controller = name;
  } else {
    throw InputError({"--compare", 0, 0},
                     "expected learned, cautious, wall-follower or random-walk, got '" + name + "'");
  }
  return line;
}

std::string LineName(const RunOptions& o) { return o.controller == "rules" ? o.driver : o.controller; }

struct Point {
  std::string line;
  double scale = 0;
  Summary summary;
};

void PrintDegradation(const std::vector<Point>& points, const RunOptions& o, int seeds, size_t scenes) {
  std::printf("noise profile %s times each scale, %zu scenes x %d seeds, time limit %.0f s\n", o.noise.c_str(), scenes,
              seeds, o.time_limit);
  std::printf("%-14s %6s %9s %6s %6s %9s %9s\n", "line", "scale", "success", "rate", "false", "median_t", "pose_err");
  for (const Point& p : points) {
    const Summary& s = p.summary;
    std::printf("%-14s %6.2f %4d/%-4d %5.1f%% %6d %9s %9s\n", p.line.c_str(), p.scale, s.successes, s.runs,
                100.0 * s.SuccessRate(), s.false_successes, Cell(s.median_time, "%.1f").c_str(),
                Cell(s.median_belief_error, "%.3f").c_str());
  }
}

// Two panels side by side, success rate and median time to the goal against the noise scale,
// one polyline per line (SVG, plain elements: opens in any browser).
std::string DegradationSvg(const std::vector<Point>& points, const std::vector<double>& scales,
                           const std::vector<std::string>& lines, const RunOptions& o) {
  constexpr double kW = 360, kH = 240, kLeft = 56, kTop = 52, kGap = 90;
  const double max_scale = std::max(*std::max_element(scales.begin(), scales.end()), 1e-9);
  double max_time = 1;
  for (const Point& p : points)
    if (std::isfinite(p.summary.median_time)) max_time = std::max(max_time, p.summary.median_time);
  max_time = std::ceil(max_time / 100) * 100;
  static constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  std::string svg;
  char buf[512];
  const double width = kLeft + 2 * kW + kGap + 150, height = kTop + kH + 60;
  std::snprintf(buf, sizeof buf,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
                "font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                width, height);
  svg += buf;
  std::snprintf(buf, sizeof buf,
                "<text x=\"%.0f\" y=\"20\" font-size=\"14\">mbl eval: %s noise times the scale</text>\n", kLeft,
                o.noise.c_str());
  svg += buf;
  for (int panel = 0; panel < 2; ++panel) {
    const double x0 = kLeft + panel * (kW + kGap), y0 = kTop;
    const double top = panel == 0 ? 100 : max_time;
    const auto px = [&](double scale) { return x0 + scale / max_scale * kW; };
    const auto py = [&](double v) { return y0 + kH - v / top * kH; };
    std::snprintf(buf, sizeof buf,
                  "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" stroke=\"#888\"/>\n", x0,
                  y0, kW, kH);
    svg += buf;
    for (int k = 0; k <= 4; ++k) {
      const double v = top * k / 4;
      std::snprintf(buf, sizeof buf,
                    "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">%.0f</text>"
                    "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#eee\"/>\n",
                    x0 - 6, py(v) + 4, v, x0, x0 + kW, py(v), py(v));
      svg += buf;
    }
    for (double scale : scales) {
      std::snprintf(buf, sizeof buf, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", px(scale),
                    y0 + kH + 16, scale);
      svg += buf;
    }
    std::snprintf(buf, sizeof buf,
                  "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">noise scale</text>"
                  "<text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                  x0 + kW / 2, y0 + kH + 34, x0, y0 - 6,
                  panel == 0 ? "success rate (%)" : "median time to the goal (s, successful runs)");
    svg += buf;
    for (size_t l = 0; l < lines.size(); ++l) {
      std::string path;
      for (const Point& p : points) {
        if (p.line != lines[l]) continue;
        const double v = panel == 0 ? 100 * p.summary.SuccessRate() : p.summary.median_time;
        if (!std::isfinite(v)) continue;  // (no successful run: no time)
        std::snprintf(buf, sizeof buf, "%s%.1f,%.1f", path.empty() ? "" : " ", px(p.scale), py(v));
        path += buf;
        std::snprintf(buf, sizeof buf, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n", px(p.scale), py(v),
                      kColours[l % 6]);
        svg += buf;
      }
      svg += "<polyline fill=\"none\" stroke-width=\"2\" stroke=\"" + std::string(kColours[l % 6]) + "\" points=\"" +
             path + "\"/>\n";
    }
  }
  for (size_t l = 0; l < lines.size(); ++l) {
    const double x = kLeft + 2 * kW + kGap + 16, y = kTop + 16 + 18 * static_cast<double>(l);
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.0f\" x2=\"%.0f\" y1=\"%.0f\" y2=\"%.0f\" stroke=\"%s\" stroke-width=\"2\"/>"
                  "<text x=\"%.0f\" y=\"%.0f\">%s</text>\n",
                  x, x + 20, y, y, kColours[l % 6], x + 26, y + 4, lines[l].c_str());
    svg += buf;
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace

void AddEvalCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Run every scene x seed and score success, time, path and collisions");
  auto scenes = std::make_shared<std::vector<std::string>>();
  auto args = std::make_shared<SceneArgs>();
  auto o = std::make_shared<RunOptions>();
  auto seeds = std::make_shared<int>(10);
  auto jobs = std::make_shared<int>(1);
  auto json = std::make_shared<bool>(false);
  auto scales = std::make_shared<std::vector<double>>();
  auto compare = std::make_shared<std::vector<std::string>>();
  auto plot = std::make_shared<std::string>();
  cmd->add_option("SCENE", *scenes, "Scene files: .sim, .wld, .maz or micromouse .txt")->required();
  cmd->add_option("--seeds", *seeds, "Seeds 1..N for every scene")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--time-limit", o->time_limit, "Simulated seconds before a run times out")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--controller", o->controller, "rules | wall-follower | random-walk (baselines)")
      ->capture_default_str();
  cmd->add_option("--module,--goal-module", o->module,
                  "The goal-module to score (find_goal: the robot at the can; push_box: the box in the target zone)")
      ->capture_default_str();
  AddRunOptions(*cmd, *o);
  // eval takes a list of scales: a degradation table with a row per scale.
  cmd->remove_option(cmd->get_option("--noise-scale"));
  cmd->add_option("--noise-scale", *scales,
                  "Every figure of the noise profile times this; a list (0,0.5,1,2,4) evaluates each and prints a "
                  "degradation table")
      ->delimiter(',')
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--compare", *compare,
                  "Lines of the degradation table, each evaluated at every scale: learned, cautious (the rules "
                  "controller's drivers), wall-follower, random-walk; default: --controller / --driver")
      ->delimiter(',');
  cmd->add_option("--plot", *plot, "Write the degradation table as an SVG plot (success rate, median time)");
  cmd->add_option("--rules", o->rules, "Behaviour table (.mbt); default: the module's own (tables/navigation.mbt)");
  cmd->add_option("--config", o->config, "Navigation settings (.yaml); default: the shipped tables/navigation.yaml");
  cmd->add_option("--cell-size", args->cell_size, "Micromouse cell size in metres")->capture_default_str();
  cmd->add_option("--sim-root", args->sim_root, "Directory that %sim% in .sim files stands for");
  cmd->add_option("--jobs", *jobs, "Runs in parallel (each run is deterministic on its own)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--json", *json, "Print the result as JSON");
  cmd->callback([scenes, args, o, seeds, jobs, json, scales, compare, plot] {
    if (o->controller != "rules" && o->controller != "wall-follower" && o->controller != "random-walk") {
      throw InputError({"--controller", 0, 0},
                       "expected rules, wall-follower or random-walk, got '" + o->controller + "'");
    }
    if (!plot->empty() && !plot->ends_with(".svg")) throw InputError({"--plot", 0, 0}, "expected an .svg file name");
    if (scales->empty()) scales->push_back(1);
    for (double k : *scales) (void)RunNoise(o->noise, k, {}, "--noise-scale");
    std::vector<Line> lines;
    for (const std::string& name : *compare) lines.push_back(MakeLine(name, *o));
    if (lines.empty()) lines.push_back({LineName(*o), *o});
    // Load everything before running anything, so bad input fails fast (exit 2).
    const ModuleType& type = RunModuleType(*o);
    const SuccessTruth truth = o->controller == "rules" ? type.truth : SuccessTruth::kRobotAtGoal;
    if (truth == SuccessTruth::kNone) {
      throw InputError({"--module", 0, 0},
                       "goal-module '" + type.name + "' has no ground-truth test: eval cannot score it");
    }
    std::vector<WorldModel> worlds;
    for (const std::string& file : *scenes) {
      SceneArgs a = *args;
      a.scene = file;
      const WorldModel& w = worlds.emplace_back(LoadScene(a));
      if (truth == SuccessTruth::kRobotAtGoal && w.goals.empty())
        throw InputError({file, 0, 0}, "scene has no goal to find");
      if (truth == SuccessTruth::kBoxAtTarget) {
        if (PushBoxIndex(w) < 0) {
          std::string why = "scene has no box to push (a `box x y phi` line)";
          for (const LoadWarning& warning : w.warnings)
            if (warning.message.starts_with("the box")) why += "; " + warning.message;
          throw InputError({file, 0, 0}, why);
        }
        if (!w.target) throw InputError({file, 0, 0}, "scene has no target zone (a `target x y` line)");
      }
    }
    LoadModuleTable(type, o->rules);
    LoadNavigationConfig(o->config);
    for (const Line& line : lines)
      if (line.options.controller == "rules") MakeDriver(line.options);  // validates --driver / --qtable

    const bool table = scales->size() > 1 || lines.size() > 1;
    std::vector<Point> points;
    nlohmann::json degradation = nlohmann::json::array();
    for (const Line& line : lines) {
      for (double k : *scales) {
        RunOptions options = line.options;
        options.noise_scale = k;
        const std::vector<SceneScore> scores = Evaluate(worlds, *scenes, options, *seeds, *jobs);
        std::vector<RunResult> all;
        for (const SceneScore& s : scores) all.insert(all.end(), s.runs.begin(), s.runs.end());
        const Summary overall = Summarise(all);
        points.push_back({line.name, k, overall});
        if (table) {
          nlohmann::json j = SummaryJson(overall);
          j["line"] = line.name;
          j["noise_scale"] = k;
          degradation.push_back(j);
          continue;
        }
        if (*json) {
          nlohmann::json out = {{"controller", options.controller},
                                {"module", options.controller == "rules" ? nlohmann::json(options.module) : nullptr},
                                {"success", SuccessMeaning(options)},
                                {"seeds", *seeds},
                                {"time_limit_s", options.time_limit},
                                {"camera_latency_s", options.camera_latency},
                                {"noise", options.noise},
                                {"noise_scale", options.noise_scale},
                                {"success_radius_m", kGoalRadius}};
          out["scenes"] = nlohmann::json::array();
          for (const SceneScore& s : scores) {
            nlohmann::json j = SummaryJson(Summarise(s.runs));
            j["scene"] = s.name;
            j["file"] = s.file;
            j["runs_detail"] = nlohmann::json::array();
            for (const RunResult& r : s.runs) j["runs_detail"].push_back(RunJson(r));
            out["scenes"].push_back(j);
          }
          out["overall"] = SummaryJson(overall);
          out["overall_success_rate"] = overall.SuccessRate();
          out["false_successes"] = overall.false_successes;
          std::cout << out.dump(2) << "\n";
        } else {
          PrintTable(scores, overall, options, *seeds);
        }
      }
    }
    if (table) {
      if (*json) {
        std::cout << nlohmann::json{{"noise", o->noise},
                                    {"seeds", *seeds},
                                    {"time_limit_s", o->time_limit},
                                    {"scenes", *scenes},
                                    {"success_radius_m", kGoalRadius},
                                    {"degradation", degradation}}
                         .dump(2)
                  << "\n";
      } else {
        PrintDegradation(points, *o, *seeds, worlds.size());
      }
    }
    if (!plot->empty()) {
      std::vector<std::string> names;
      names.reserve(lines.size());
      for (const Line& line : lines) names.push_back(line.name);
      WriteFileAtomically(*plot, DegradationSvg(points, *scales, names, *o), "plot");
    }
    ExitCode() = 0;
  });
}

}  // namespace mbl::app
