// `mbl eval SCENE... [--seeds N]`: runs the goal-module (or a baseline) on every scene x seed
// and scores it with ground truth: a success is the module's own success report AND what its
// type's SuccessTruth checks (find_goal: the robot truly within kGoalRadius of a goal; push_box:
// the box truly inside the target zone); a reported success the truth denies is a false success.
// The runs are a batch (batch/batch.h): --jobs threads, and MPI ranks under mpirun or srun; a
// results log keeps every finished run (--results, --resume). `mbl eval compare A B` tests two
// logs against each other. Exit 0 after a complete evaluation, 2 on bad input.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <vector>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/eval.h"
#include "app/eval_report.h"
#include "app/report.h"
#include "app/run_scene.h"
#include "app/scene_args.h"
#include "batch/batch.h"
#include "batch/results_log.h"
#include "batch/stats.h"
#include "core/error.h"
#include "core/file.h"
#include "sim/world_info.h"

namespace mbl::app {
namespace {

void PrintTable(const Point& p, int seeds) {
  const RunOptions& o = p.options;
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
  for (const SceneScore& scene : p.scenes) row(scene.name, Summarise(scene.runs));
  const Summary overall = p.Overall();
  row("overall", overall);
  std::printf("overall success rate %.1f%%, %d false successes\n", 100.0 * overall.SuccessRate(),
              overall.false_successes);
}

void PrintDegradation(const std::vector<Point>& points, const RunOptions& o, int seeds, size_t scenes) {
  std::printf("noise profile %s times each scale, %zu scenes x %d seeds, time limit %.0f s\n", o.noise.c_str(), scenes,
              seeds, o.time_limit);
  std::printf("%-14s %6s %9s %6s %6s %9s %9s\n", "line", "scale", "success", "rate", "false", "median_t", "pose_err");
  for (const Point& p : points) {
    const Summary s = p.Overall();
    std::printf("%-14s %6.2f %4d/%-4d %5.1f%% %6d %9s %9s\n", p.line.c_str(), p.scale, s.successes, s.runs,
                100.0 * s.SuccessRate(), s.false_successes, Cell(s.median_time, "%.1f").c_str(),
                Cell(s.median_belief_error, "%.3f").c_str());
  }
}

// What --json prints: one table, or the degradation table of several lines and scales.
nlohmann::json EvalJson(const std::vector<Point>& points, const std::vector<std::string>& files, int seeds,
                        bool degradation) {
  if (degradation) {
    nlohmann::json table = nlohmann::json::array();
    for (const Point& p : points) {
      nlohmann::json j = SummaryJson(p.Overall());
      j["line"] = p.line;
      j["noise_scale"] = p.scale;
      table.push_back(j);
    }
    const RunOptions& o = points.front().options;
    return {{"noise", o.noise},
            {"seeds", seeds},
            {"time_limit_s", o.time_limit},
            {"scenes", files},
            {"success_radius_m", kGoalRadius},
            {"degradation", table}};
  }
  const Point& p = points.front();
  const RunOptions& o = p.options;
  const Summary overall = p.Overall();
  nlohmann::json out = {{"controller", o.controller},
                        {"module", o.controller == "rules" ? nlohmann::json(o.module) : nullptr},
                        {"success", SuccessMeaning(o)},
                        {"seeds", seeds},
                        {"time_limit_s", o.time_limit},
                        {"camera_latency_s", o.camera_latency},
                        {"noise", o.noise},
                        {"noise_scale", o.noise_scale},
                        {"success_radius_m", kGoalRadius}};
  out["scenes"] = nlohmann::json::array();
  for (const SceneScore& s : p.scenes) {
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
  return out;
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

// The jobs of an evaluation: point x scene x seed, numbered in that order.
struct Jobs {
  size_t points = 0, scenes = 0, seeds = 0;
  size_t Count() const { return points * scenes * seeds; }
  size_t Point(size_t job) const { return job / (scenes * seeds); }
  size_t Scene(size_t job) const { return job / seeds % scenes; }
  size_t Seed(size_t job) const { return job % seeds + 1; }
};

// How long a run of `world` is expected to take, relative to other scenes', when nothing was
// measured: the length of its walls (the robot explores along them, and vision sees them; on
// the shipped set this orders the scenes' median run times well: docs/cluster.md).
double ExpectedCost(const WorldModel& world) { return TotalWallLength(world); }

void RunEvaluation(const CLI::App& cmd, const std::vector<std::string>& files, const SceneArgs& args,
                   const RunOptions& o, int seeds, int threads, bool json, std::vector<double> scales,
                   const std::vector<std::string>& compare, const std::string& plot, const std::string& results,
                   const std::string& resume, const std::string& report) {
  if (o.controller != "rules" && o.controller != "wall-follower" && o.controller != "random-walk") {
    throw InputError({"--controller", 0, 0},
                     "expected rules, wall-follower or random-walk, got '" + o.controller + "'");
  }
  if (!plot.empty() && !plot.ends_with(".svg")) throw InputError({"--plot", 0, 0}, "expected an .svg file name");
  if (!results.empty() && !resume.empty())
    throw InputError({"--resume", 0, 0}, "--resume FILE continues FILE: give it or --results, not both");
  if (scales.empty()) scales.push_back(1);
  for (double k : scales) (void)RunNoise(o.noise, k, {}, "--noise-scale");
  std::vector<Line> lines;
  lines.reserve(compare.size());
  for (const std::string& name : compare) lines.push_back(MakeLine(name, o));
  if (lines.empty()) lines.push_back({LineName(o), o});
  // Load everything before running anything, so bad input fails fast (exit 2).
  const ModuleType& type = RunModuleType(o);
  const SuccessTruth truth = o.controller == "rules" ? type.truth : SuccessTruth::kRobotAtGoal;
  if (truth == SuccessTruth::kNone) {
    throw InputError({"--module", 0, 0},
                     "goal-module '" + type.name + "' has no ground-truth test: eval cannot score it");
  }
  std::vector<WorldModel> worlds;
  for (const std::string& file : files) {
    SceneArgs a = args;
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
  LoadModuleTable(type, o.rules);
  LoadNavigationConfig(o.config);
  for (const Line& line : lines)
    if (line.options.controller == "rules") MakeDriver(line.options);  // validates --driver / --qtable

  std::vector<Point> points;
  for (const Line& line : lines) {
    for (double k : scales) {
      Point& p = points.emplace_back();
      p.line = line.name;
      p.scale = k;
      p.options = line.options;
      p.options.noise_scale = k;
      p.options.progress = false;
      for (size_t i = 0; i < worlds.size(); ++i) {
        p.scenes.push_back({worlds[i].name, files[i], {}});
        p.scenes.back().runs.resize(static_cast<size_t>(seeds));
      }
    }
  }
  const Jobs jobs{points.size(), worlds.size(), static_cast<size_t>(seeds)};
  const auto key_of = [&](size_t job) {
    const Point& p = points[jobs.Point(job)];
    return nlohmann::json{{"line", p.line},
                          {"noise_scale", p.scale},
                          {"scene", files[jobs.Scene(job)]},
                          {"scene_name", worlds[jobs.Scene(job)].name},
                          {"seed", jobs.Seed(job)}};
  };
  const auto describe = [&](size_t job) {
    const Point& p = points[jobs.Point(job)];
    std::string text = "scene " + worlds[jobs.Scene(job)].name + ", seed " + std::to_string(jobs.Seed(job));
    if (points.size() > 1) text += ", " + p.line + " noise x" + Cell(p.scale, "%g");
    return text;
  };
  const auto slot = [&](size_t job) -> RunResult& {
    return points[jobs.Point(job)].scenes[jobs.Scene(job)].runs[jobs.Seed(job) - 1];
  };

  batch::Hooks hooks;
  hooks.run = [&](size_t job) {
    RunOptions run = points[jobs.Point(job)].options;
    run.seed = jobs.Seed(job);
    return RunRecord(RunScene(worlds[jobs.Scene(job)], run));
  };
  hooks.describe = describe;
  const batch::Place place = batch::ThisProcess();
  if (place.rank != 0) {  // a worker: rank 0 has the log, the results and the output
    (void)batch::Run({}, threads, hooks);
    ExitCode() = 0;
    return;
  }

  const nlohmann::json header = {
      {"batch", "eval"},
      {"jobs", jobs.Count()},
      {"config", GivenOptions(cmd, {"--jobs", "--json", "--results", "--resume", "--report", "--plot", "--help"})}};
  std::optional<batch::ResultsLog> log;
  if (!resume.empty()) log.emplace(batch::ResultsLog::Resume(resume, header, key_of));
  if (!results.empty()) log.emplace(batch::ResultsLog::Create(results, header));
  std::vector<bool> done(jobs.Count(), false);
  std::vector<double> job_s(jobs.Count(), 0);
  std::map<size_t, std::vector<double>> scene_s;  // measured run times per scene, for the order
  size_t resumed = 0;
  if (log) {
    for (const auto& [job, record] : log->Prior().done) {
      slot(job) = RunFromRecord(record.result, {log->Path(), 0, 0});
      done[job] = true;
      job_s[job] = record.wall_s;
      scene_s[jobs.Scene(job)].push_back(record.wall_s);
      ++resumed;
    }
    if (!resume.empty()) {
      std::cerr << "resuming " << resume << ": " << resumed << " of " << jobs.Count() << " runs done";
      if (!log->Prior().lost.empty()) {
        std::cerr << "; lost when it stopped (run again now):";
        for (const auto& [job, lost] : log->Prior().lost)
          std::cerr << "\n  " << describe(job) << " (rank " << lost.rank << ", pid " << lost.pid << ")";
      }
      std::cerr << "\n";
    }
  }
  // Longest expected first: a scene's measured median when the log has one, else its walls.
  std::vector<double> cost(worlds.size());
  for (size_t s = 0; s < worlds.size(); ++s)
    cost[s] = scene_s.contains(s) ? 1e6 * Median(scene_s[s]) : ExpectedCost(worlds[s]);
  std::vector<size_t> todo;
  for (size_t job = 0; job < jobs.Count(); ++job)
    if (!done[job]) todo.push_back(job);
  std::stable_sort(todo.begin(), todo.end(),
                   [&](size_t a, size_t b) { return cost[jobs.Scene(a)] > cost[jobs.Scene(b)]; });

  hooks.started = [&](size_t job, int rank, int pid) {
    if (log) log->Started(job, key_of(job), rank, pid);
  };
  hooks.finished = [&](const batch::Finished& f) {
    slot(f.job) = RunFromRecord(f.result, {"rank " + std::to_string(f.rank), 0, 0});
    done[f.job] = true;
    job_s[f.job] = f.wall_s;
    if (log) log->Finished(f.job, key_of(f.job), f.result, f.rank, f.wall_s);
  };
  if (log) {
    hooks.on_interrupt = "every finished run is in " + log->Path() + ": the same command with --resume " + log->Path() +
                         " runs only the rest";
  } else {
    hooks.on_interrupt = "(--results FILE keeps every finished run, so that --resume FILE runs only the rest)";
  }
  const auto start = std::chrono::steady_clock::now();
  const batch::Stats stats = batch::Run(todo, threads, hooks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (size_t job = 0; job < jobs.Count(); ++job)
    if (!done[job]) throw std::runtime_error("internal: " + describe(job) + " has no result");
  if (stats.ranks > 1 || log) {
    double sum = 0;
    for (size_t job : todo) sum += job_s[job];
    std::fprintf(stderr, "eval: %zu runs on %d rank%s x %d thread%s in %.1f s (%.1f s of runs", todo.size(),
                 stats.ranks, stats.ranks == 1 ? "" : "s", stats.threads, stats.threads == 1 ? "" : "s", wall, sum);
    if (wall > 0 && !todo.empty())
      std::fprintf(stderr, ", workers busy %.0f %%", 100 * sum / (wall * stats.ranks * stats.threads));
    std::fprintf(stderr, "); scheduling wait per run (mean / median / p95 / max) %s",
                 batch::DescribeWaits(stats.wait_s).c_str());
    if (!stats.handle_s.empty())
      std::fprintf(stderr, "; rank 0 per result of another rank %s", batch::DescribeWaits(stats.handle_s).c_str());
    std::fprintf(stderr, "\n");
  }

  const bool degradation = points.size() > 1;
  const nlohmann::json out = EvalJson(points, files, seeds, degradation);
  if (json) {
    std::cout << out.dump(2) << "\n";
  } else if (degradation) {
    PrintDegradation(points, o, seeds, worlds.size());
  } else {
    PrintTable(points.front(), seeds);
  }
  if (!plot.empty()) PlotDegradation(plot, points);
  if (!report.empty()) {
    ScheduleFacts facts{stats.ranks, stats.threads, wall, job_s, batch::DescribeWaits(stats.wait_s),
                        resumed,     stats.handle_s};
    WriteEvalReport(report, points, seeds, facts, out.dump(2) + "\n");
    if (!json) std::printf("wrote %s/summary.md\n", report.c_str());
  }
  ExitCode() = 0;
}

// The runs of one eval results log, by scene, for `eval compare`.
struct LoggedTable {
  std::string path, line;
  double scale = 1;
  std::vector<std::string> scenes;                     // files, in the log's order
  std::map<std::string, std::string> names;            // by file
  std::map<std::string, std::vector<RunResult>> runs;  // by file
};

LoggedTable ReadTable(const std::string& path) {
  const batch::LogContents log = batch::ReadResultsLog(path);
  if (!log.header.contains("batch") || log.header["batch"] != "eval")
    throw InputError({path, 1, 0}, "expected the results log of an `mbl eval` (--results FILE)");
  const size_t total = log.header["jobs"].get<size_t>();
  if (log.done.size() != total) {
    throw InputError({path, 0, 0}, std::to_string(log.done.size()) + " of " + std::to_string(total) +
                                       " runs finished: complete it first (the same command with --resume " + path +
                                       ")");
  }
  LoggedTable t;
  t.path = path;
  std::set<std::pair<std::string, double>> groups;
  for (const auto& [job, done] : log.done) {
    const nlohmann::json& key = done.key;
    if (!key.is_object() || !key.value("scene", nlohmann::json()).is_string() ||
        !key.value("line", nlohmann::json()).is_string() || !key.value("noise_scale", nlohmann::json()).is_number())
      throw InputError({path, 0, 0}, "job " + std::to_string(job) + " has no scene, line and noise_scale key");
    const std::string scene = key["scene"].get<std::string>();
    t.line = key["line"].get<std::string>();
    t.scale = key["noise_scale"].get<double>();
    groups.insert({t.line, t.scale});
    if (!t.runs.contains(scene)) t.scenes.push_back(scene);
    t.names[scene] =
        key.contains("scene_name") && key["scene_name"].is_string() ? key["scene_name"].get<std::string>() : scene;
    t.runs[scene].push_back(RunFromRecord(done.result, {path, 0, 0}));
  }
  if (groups.size() > 1) {
    throw InputError({path, 0, 0}, "holds " + std::to_string(groups.size()) +
                                       " tables (lines x noise scales): compare takes logs of one line at one scale");
  }
  return t;
}

void RunCompare(const std::string& a_path, const std::string& b_path, double alpha, bool json) {
  const LoggedTable a = ReadTable(a_path), b = ReadTable(b_path);
  std::vector<std::string> scenes;
  for (const std::string& s : a.scenes)
    if (b.runs.contains(s)) scenes.push_back(s);
  if (scenes.empty()) throw InputError({b_path, 0, 0}, "has none of " + a_path + "'s scenes");
  struct Row {
    std::string scene;
    Summary sa, sb;
    double fisher = 1, mw = 1, fisher_holm = 1, mw_holm = 1, u = 0;
    bool exact = false;
  };
  const auto times = [](const std::vector<RunResult>& runs) {
    std::vector<double> t;
    for (const RunResult& r : runs)
      if (TrueSuccess(r)) t.push_back(r.sim_time);
    return t;
  };
  std::vector<Row> rows;
  std::vector<RunResult> all_a, all_b;
  for (const std::string& s : scenes) {
    const std::vector<RunResult>& ra = a.runs.at(s);
    const std::vector<RunResult>& rb = b.runs.at(s);
    all_a.insert(all_a.end(), ra.begin(), ra.end());
    all_b.insert(all_b.end(), rb.begin(), rb.end());
    Row row{a.names.at(s), Summarise(ra), Summarise(rb)};
    row.fisher = batch::FisherExact(row.sa.successes, row.sa.runs, row.sb.successes, row.sb.runs);
    const batch::MannWhitney mw = batch::MannWhitneyU(times(ra), times(rb));
    row.mw = mw.p, row.u = mw.u, row.exact = mw.exact;
    rows.push_back(row);
  }
  std::vector<double> pf, pm;
  for (const Row& r : rows) pf.push_back(r.fisher), pm.push_back(r.mw);
  const std::vector<double> hf = batch::Holm(pf), hm = batch::Holm(pm);
  for (size_t i = 0; i < rows.size(); ++i) rows[i].fisher_holm = hf[i], rows[i].mw_holm = hm[i];
  Row overall{"overall", Summarise(all_a), Summarise(all_b)};
  overall.fisher = overall.fisher_holm =
      batch::FisherExact(overall.sa.successes, overall.sa.runs, overall.sb.successes, overall.sb.runs);
  const batch::MannWhitney mw = batch::MannWhitneyU(times(all_a), times(all_b));
  overall.mw = overall.mw_holm = mw.p, overall.u = mw.u, overall.exact = mw.exact;
  // A verdict needs the (adjusted) p below alpha.
  const auto success_verdict = [&](const Row& r) -> std::string {
    if (r.fisher_holm >= alpha || r.sa.SuccessRate() == r.sb.SuccessRate()) return "";
    return r.sa.SuccessRate() > r.sb.SuccessRate() ? "A" : "B";
  };
  const auto time_verdict = [&](const Row& r) -> std::string {
    if (r.mw_holm >= alpha || !std::isfinite(r.sa.median_time) || !std::isfinite(r.sb.median_time)) return "";
    return r.sa.median_time < r.sb.median_time ? "A" : "B";
  };
  if (json) {
    const auto side = [](const Summary& s) {
      return nlohmann::json{
          {"runs", s.runs}, {"successes", s.successes}, {"median_time_to_goal_s", JsonNumber(s.median_time)}};
    };
    const auto row_json = [&](const Row& r) {
      const std::string sv = success_verdict(r), tv = time_verdict(r);
      return nlohmann::json{{"scene", r.scene},
                            {"a", side(r.sa)},
                            {"b", side(r.sb)},
                            {"fisher_p", r.fisher},
                            {"fisher_p_holm", r.fisher_holm},
                            {"mann_whitney_u", r.u},
                            {"mann_whitney_exact", r.exact},
                            {"mann_whitney_p", r.mw},
                            {"mann_whitney_p_holm", r.mw_holm},
                            {"more_successes", sv.empty() ? nlohmann::json(nullptr) : nlohmann::json(sv)},
                            {"faster", tv.empty() ? nlohmann::json(nullptr) : nlohmann::json(tv)}};
    };
    nlohmann::json out = {{"a", {{"file", a.path}, {"line", a.line}, {"noise_scale", a.scale}}},
                          {"b", {{"file", b.path}, {"line", b.line}, {"noise_scale", b.scale}}},
                          {"alpha", alpha},
                          {"scenes", nlohmann::json::array()}};
    for (const Row& r : rows) out["scenes"].push_back(row_json(r));
    out["overall"] = row_json(overall);
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::printf("A: %s (%s, noise x%g)\nB: %s (%s, noise x%g)\n", a.path.c_str(), a.line.c_str(), a.scale, b.path.c_str(),
              b.line.c_str(), b.scale);
  std::printf(
      "successes: Fisher's exact test; time to the goal (successful runs): Mann-Whitney U; per-scene p "
      "adjusted by Holm over %zu scenes; verdict at p < %g\n",
      rows.size(), alpha);
  std::printf("%-24s %9s %9s %8s %9s %9s %8s  %s\n", "scene", "success A", "success B", "p", "median_t A", "median_t B",
              "p", "verdict");
  const auto print = [&](const Row& r) {
    const std::string sv = success_verdict(r), tv = time_verdict(r);
    std::string verdict;
    if (!sv.empty()) verdict = sv + " succeeds more";
    if (!tv.empty()) verdict += (verdict.empty() ? "" : ", ") + tv + " is faster";
    if (verdict.empty()) verdict = "no significant difference";
    std::printf("%-24s %4d/%-4d %4d/%-4d %8.3g %9s %9s %8.3g  %s\n", r.scene.c_str(), r.sa.successes, r.sa.runs,
                r.sb.successes, r.sb.runs, r.fisher_holm, Cell(r.sa.median_time, "%.1f").c_str(),
                Cell(r.sb.median_time, "%.1f").c_str(), r.mw_holm, verdict.c_str());
  };
  for (const Row& r : rows) print(r);
  print(overall);
  if (scenes.size() < a.scenes.size() || scenes.size() < b.scenes.size())
    std::printf("(only the %zu scenes both logs have)\n", scenes.size());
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
  auto results = std::make_shared<std::string>();
  auto resume = std::make_shared<std::string>();
  auto report = std::make_shared<std::string>();
  cmd->add_option("SCENE", *scenes, "Scene files: .sim, .wld, .maz or micromouse .txt");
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
  cmd->add_option("--plot", *plot, "Write the degradation table as an SVG plot (success rate, median time; gnuplot)");
  cmd->add_option("--rules", o->rules, "Behaviour table (.mbt); default: the module's own (tables/navigation.mbt)");
  cmd->add_option("--config", o->config, "Navigation settings (.yaml); default: the shipped tables/navigation.yaml");
  cmd->add_option("--cell-size", args->cell_size, "Micromouse cell size in metres")->capture_default_str();
  cmd->add_option("--sim-root", args->sim_root, "Directory that %sim% in .sim files stands for");
  cmd->add_option("--jobs", *jobs, "Runs in parallel on this machine (under mpirun or srun: on each rank)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--results", *results,
                  "Append every finished run to this results log (JSON lines; a new file), so that --resume can "
                  "continue an interrupted evaluation");
  cmd->add_option("--resume", *resume,
                  "Continue the results log of an interrupted evaluation (the same command): run only what it lacks");
  cmd->add_option("--report", *report,
                  "Write a report to this directory: summary.md (tables, commit, command, date) and gnuplot plots");
  cmd->add_flag("--json", *json, "Print the result as JSON");

  auto* cmp = cmd->add_subcommand("compare", "Which of two evaluations is better, per scene, with significance tests");
  auto a = std::make_shared<std::string>(), b = std::make_shared<std::string>();
  auto alpha = std::make_shared<double>(0.05);
  auto cmp_json = std::make_shared<bool>(false);
  cmp->add_option("A", *a, "Results log of one evaluation (eval --results)")->required();
  cmp->add_option("B", *b, "Results log of the other")->required();
  cmp->add_option("--alpha", *alpha, "Significance level of a verdict")
      ->check(CLI::Range(1e-9, 0.5))
      ->capture_default_str();
  cmp->add_flag("--json", *cmp_json, "Print the comparison as JSON");
  cmp->callback([a, b, alpha, cmp_json] {
    RunCompare(*a, *b, *alpha, *cmp_json);
    ExitCode() = 0;
  });
  cmd->require_subcommand(0, 1);

  cmd->callback([cmd, cmp, scenes, args, o, seeds, jobs, json, scales, compare, plot, results, resume, report] {
    if (cmp->parsed()) return;
    if (scenes->empty()) throw InputError({"SCENE", 0, 0}, "expected at least one scene file");
    RunEvaluation(*cmd, *scenes, *args, *o, *seeds, *jobs, *json, *scales, *compare, *plot, *results, *resume, *report);
  });
}

}  // namespace mbl::app
