// `mbl learn`: Q-learning of point-to-point driving in the kinematic mode, scored against the
// time-optimal limits; `mbl learn experiment`: plain vs replay vs hindsight replay, the last two
// with and without demonstrations, over seeds, with a table and a gnuplot plot; `mbl demo
// record`: the scripted demonstrator's file.
// Exit 0 on success, 2 on bad input.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/report.h"
#include "app/run_scene.h"
#include "app/sim_training.h"
#include "batch/batch.h"
#include "batch/results_log.h"
#include "core/error.h"
#include "learn/demo.h"
#include "learn/experiment.h"
#include "learn/learned_driver.h"
#include "nav/driver.h"
#include "run/runner.h"
#include "sim/scene_loader.h"
#include "sim/sim_robot.h"

namespace mbl::app {
namespace {

using learn::CurvePoint;

// A one-line progress bar on stderr, only on a terminal.
class Progress {
 public:
  explicit Progress(bool enabled) : on_(enabled && isatty(STDERR_FILENO)) {}
  void Show(double fraction, const std::string& text) {
    if (!on_) return;
    const int width = 30, filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width);
    std::fprintf(stderr, "\r[%s%s] %3d%% %s", std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(width - filled), ' ').c_str(), static_cast<int>(100 * fraction),
                 text.c_str());
  }
  ~Progress() {
    if (on_) std::fprintf(stderr, "\r%100s\r", "");
  }

 private:
  bool on_;
};

std::string Fixed(double x, int digits) {
  if (!std::isfinite(x)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

void WriteCurveCsv(const std::string& path, const std::vector<CurvePoint>& curve) {
  std::ofstream out(path);
  out << "steps,sim_hours,time_ratio,failure_rate\n";
  for (const CurvePoint& p : curve)
    out << p.steps << "," << p.sim_hours << "," << p.time_ratio << "," << p.failure_rate << "\n";
  if (!out) throw InputError({path, 0, 0}, "cannot write the learning curve");
}

struct LearnArgs {
  std::string qtable;
  int64_t steps = 0;
  double sim_hours = 0;
  std::vector<std::string> demos;
  int replay = 8;
  int dyna = 0;
  int relabel = 0;
  uint64_t seed = 1;
  std::string curve;
  bool json = false;
  bool progressive = false;
  int64_t eval_every = 0;
  std::string robot = "S4Y";
  double epsilon = learn::LearnParams{}.epsilon_start;
  double epsilon_steps = learn::LearnParams{}.epsilon_steps;
  bool no_backwards = false;
  bool uniform = false;
  double max_speed = 0;
  int64_t progressive_steps = learn::LearnParams{}.progressive_steps;
  bool sim = false;
  std::string noise = "realistic";
  double noise_scale = 1;
};

void RunLearn(const LearnArgs& args) {
  if (args.qtable.empty()) throw InputError({"--qtable", 0, 0}, "expected --qtable FILE (where to save the table)");
  if (args.sim && args.relabel > 0) {
    // The simulator's robot accelerates, so its path is not the action's arc that SameMotion assumes.
    throw InputError({"--relabel", 0, 0},
                     "hindsight relabelling needs the kinematic mode's exact arcs; drop --sim or --relabel");
  }
  const RobotSpec robot = LoadRobot(args.robot);
  learn::ProblemDef def = learn::DefaultProblem(robot);
  if (args.max_speed > 0) def.actions.max_speed = std::min(def.actions.max_speed, args.max_speed);
  learn::LearnParams params;
  params.replay = args.replay;
  params.dyna = args.dyna;
  params.relabel = args.relabel;
  params.progressive = args.progressive;
  params.progressive_steps = args.progressive_steps;
  params.epsilon_start = args.epsilon;
  params.epsilon_steps = args.epsilon_steps;
  params.replay_backwards = !args.no_backwards;
  params.intensive = !args.uniform;
  int64_t steps = args.steps;
  if (args.sim_hours > 0) {
    steps = static_cast<int64_t>(std::ceil(args.sim_hours * 3600 / def.actions.duration)) * 2;  // bounded by time below
  }
  if (steps <= 0) steps = 200000;
  const int64_t every = args.eval_every > 0 ? args.eval_every : std::max<int64_t>(1000, steps / 100);

  const auto wall_start = std::chrono::steady_clock::now();
  const learn::Reference ref = learn::ComputeReference(def);
  learn::QLearner learner(def, params, args.seed);
  if (args.sim_hours > 0) learner.LimitSimSeconds(args.sim_hours * 3600);
  int demo_transitions = 0;
  for (const std::string& file : args.demos) demo_transitions += learner.AddDemonstrations(learn::LoadDemos(file));
  Progress progress(!args.json);
  const auto train_start = std::chrono::steady_clock::now();
  std::vector<CurvePoint> curve;
  SimTrainingResult sim_result;
  if (args.sim) {
    // The simulator: the goal-module with tables/learning.mbt in an empty world (3.2), scored
    // every `every` steps like the kinematic mode.
    const double seconds = (args.sim_hours > 0 ? args.sim_hours : 0.5) * 3600;
    const auto point = [&](const learn::QLearner& l, double sim_time) {
      const learn::Evaluation e = learn::EvaluateLearner(l, ref);
      curve.push_back({l.Steps(), l.SimSeconds() / 3600, e.time_ratio, e.failure_rate});
      progress.Show(sim_time / seconds, std::to_string(l.Steps()) + " steps, " + Fixed(sim_time / 3600, 2) +
                                            " h, ratio " + Fixed(e.time_ratio, 3) + ", failures " +
                                            Fixed(100 * e.failure_rate, 1) + "%");
    };
    point(learner, 0);
    int64_t next = every;
    const NoiseModel noise = RunNoise(args.noise, args.noise_scale, LoadRobotNoise(args.robot, DiskReader()));
    sim_result = TrainInSimulator(
        learner, robot, seconds, args.seed,
        [&](const learn::QLearner& l, double t) {
          if (l.Steps() >= next) {
            point(l, t);
            next += every;
          }
        },
        noise);
    if (curve.back().steps != learner.Steps()) point(learner, seconds);
  } else {
    curve = learn::TrainWithCurve(learner, ref, steps, every, [&](const learn::QLearner& l, const CurvePoint& p) {
      const double f = args.sim_hours > 0 ? l.SimSeconds() / (args.sim_hours * 3600)
                                          : static_cast<double>(l.Steps()) / static_cast<double>(steps);
      progress.Show(f, std::to_string(l.Steps()) + " steps, " + Fixed(p.sim_hours, 2) + " h, ratio " +
                           Fixed(p.time_ratio, 3) + ", failures " + Fixed(100 * p.failure_rate, 1) + "%");
    });
  }
  const double train_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - train_start).count();
  learn::SaveQTable(learner.Table(), args.qtable);
  if (!args.curve.empty()) WriteCurveCsv(args.curve, curve);
  const learn::Evaluation e = learn::EvaluateLearner(learner, ref);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  double grid_mean = 0;
  for (int s = 0; s < static_cast<int>(ref.grid.value.size()) - 1; ++s) grid_mean += ref.grid.value[s];
  grid_mean /= static_cast<double>(ref.grid.value.size() - 1);
  const int64_t to11 = learn::StepsToReach(curve, 1.1);
  if (args.json) {
    std::cout << nlohmann::json{{"qtable", args.qtable},
                                {"steps", learner.Steps()},
                                {"episodes", learner.Episodes()},
                                {"sim_hours", learner.SimSeconds() / 3600},
                                {"demo_transitions", demo_transitions},
                                {"replay", args.replay},
                                {"dyna", args.dyna},
                                {"relabel", args.relabel},
                                {"seed", args.seed},
                                {"time_ratio", e.time_ratio},
                                {"failure_rate", e.failure_rate},
                                {"mean_time_s", e.mean_time},
                                {"mean_t_star_s", e.mean_optimal},
                                {"mean_t_star_grid_s", grid_mean},
                                {"mean_rotation_deg", RadToDeg(e.mean_rotation)},
                                {"grid_policy_rotation_deg", RadToDeg(ref.grid_policy.mean_rotation)},
                                {"grid_policy_time_ratio", ref.grid_policy.time_ratio},
                                {"steps_to_1_1", to11 < 0 ? nlohmann::json(nullptr) : nlohmann::json(to11)},
                                {"mode", args.sim ? "simulator" : "kinematic"},
                                {"goals_cancelled", sim_result.goals_cancelled},
                                {"collisions", sim_result.collisions},
                                {"train_wall_s", train_wall},
                                {"wall_s", wall}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "learned " << learner.Steps() << " steps (" << Fixed(learner.SimSeconds() / 3600, 2)
              << " h simulated, " << learner.Episodes() << " goals) in " << Fixed(train_wall, 2)
              << " s wall (incl. evaluations)\n"
              << "greedy policy over " << ref.optimal.size() << " test goals: mean " << Fixed(e.mean_time, 3)
              << " s = " << Fixed(e.time_ratio, 3) << " x T*_grid, failures " << Fixed(100 * e.failure_rate, 1)
              << "%; T* " << Fixed(e.mean_optimal, 3)
              << " s (value-iteration policy: " << Fixed(ref.grid_policy.time_ratio, 3) << " x T*_grid); turning "
              << Fixed(RadToDeg(e.mean_rotation), 0) << " deg per goal (value-iteration policy "
              << Fixed(RadToDeg(ref.grid_policy.mean_rotation), 0) << ")\n"
              << "steps to 1.1 x T*_grid: " << (to11 < 0 ? std::string("not reached") : std::to_string(to11)) << "\n"
              << "saved " << args.qtable << "\n";
  }
}

struct Arm {
  std::string name;
  int replay = 0;
  bool demos = false;
  int relabel = 0;
};

// How many times fewer median steps to 1.1 x T*_grid arm `a` needed than arm `b`, as text.
std::string SpeedUp(const nlohmann::json& summary, const std::string& a, const std::string& b) {
  const auto steps = [&](const std::string& arm) {
    const nlohmann::json& m = summary[arm]["median_steps_to_1_1"];
    return m.is_null() ? std::numeric_limits<double>::infinity() : m.get<double>();
  };
  const double sa = steps(a), sb = steps(b);
  if (!std::isfinite(sa)) return a + " did not reach it";
  if (!std::isfinite(sb))
    return "more than " + Fixed(static_cast<double>(summary["steps"].get<int64_t>()) / sa, 1) + "x (" + b +
           " did not reach it)";
  return Fixed(sb / sa, 1) + "x";
}

// gnuplot's plot command, one line per arm (median.csv: ratio and failure per arm from column 2).
std::string Plot(const std::vector<Arm>& arms, int first_column) {
  std::string out = "plot ";
  for (size_t i = 0; i < arms.size(); ++i) {
    out += (i ? ", '' using 1:" : "'median.csv' using 1:") + std::to_string(first_column + 2 * static_cast<int>(i)) +
           " with lines lw 2 title '" + arms[i].name + "'";
  }
  return out;
}

nlohmann::json CurveJson(const std::vector<CurvePoint>& curve) {
  nlohmann::json j = nlohmann::json::array();
  for (const CurvePoint& p : curve) j.push_back({p.steps, p.sim_hours, p.time_ratio, p.failure_rate});
  return j;
}

// A run's result {"curve": CurveJson} back (InputError at `where` when it is not one).
std::vector<CurvePoint> CurveFromJson(const nlohmann::json& result, const SourceLocation& where) {
  std::vector<CurvePoint> curve;
  const nlohmann::json none;
  const nlohmann::json& j = result.is_object() && result.contains("curve") ? result["curve"] : none;
  if (!j.is_array() || j.empty())
    throw InputError(where, "expected a learning curve: [[steps, h, ratio, failures], ...]");
  for (const nlohmann::json& p : j) {
    if (!p.is_array() || p.size() != 4 || !p[0].is_number_integer() || !p[1].is_number() || !p[2].is_number() ||
        !p[3].is_number())
      throw InputError(where, "expected a learning curve point [steps, h, ratio, failures]");
    curve.push_back({p[0].get<int64_t>(), p[1].get<double>(), p[2].get<double>(), p[3].get<double>()});
  }
  return curve;
}

void RunExperiment(const CLI::App& cmd, int seeds, int64_t steps, int64_t every, double demo_seconds, int relabel,
                   const std::string& dir, bool json, int threads, bool resume) {
  if (dir.empty()) throw InputError({"-o", 0, 0}, "expected -o DIR");
  const learn::ProblemDef def = learn::DefaultProblem(*BuiltinRobot("S4Y"));
  const learn::Reference ref = learn::ComputeReference(def);
  const std::vector<Arm> arms = {{"plain", 0, false},
                                 {"replay", 8, false},
                                 {"replay+demos", 8, true},
                                 {"hindsight", 8, false, relabel},
                                 {"hindsight+demos", 8, true, relabel}};
  // The runs, arm x seed, are a batch (batch/batch.h): --jobs threads, MPI ranks under mpirun.
  const size_t seeds_n = static_cast<size_t>(seeds);
  const auto arm_of = [&](size_t job) -> const Arm& { return arms[job / seeds_n]; };
  const auto seed_of = [&](size_t job) { return static_cast<int>(job % seeds_n) + 1; };
  const auto demos_of = [&](int seed) {
    Rng demo_rng(1000 + static_cast<uint64_t>(seed));
    return learn::RecordDemonstrations(def, demo_seconds, demo_rng);
  };
  batch::Hooks hooks;
  hooks.run = [&](size_t job) {
    const Arm& arm = arm_of(job);
    learn::LearnParams params;
    params.replay = arm.replay;
    params.relabel = arm.relabel;
    learn::QLearner learner(def, params, static_cast<uint64_t>(seed_of(job)));
    if (arm.demos) learner.AddDemonstrations(demos_of(seed_of(job)));
    return nlohmann::json{{"curve", CurveJson(learn::TrainWithCurve(learner, ref, steps, every))}};
  };
  hooks.describe = [&](size_t job) { return arm_of(job).name + " seed " + std::to_string(seed_of(job)); };
  if (batch::ThisProcess().rank != 0) {
    (void)batch::Run({}, threads, hooks);
    return;
  }

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError({dir, 0, 0}, "cannot create the output directory" +
                                      (ec ? ": " + ec.message() : std::string(": a file is in the way")));
  }
  const std::string log_path = dir + "/runs.jsonl";
  const nlohmann::json header = {{"batch", "learn experiment"},
                                 {"jobs", arms.size() * seeds_n},
                                 {"config", GivenOptions(cmd, {"--jobs", "--json", "--resume", "--output", "--help"})}};
  const auto key_of = [&](size_t job) { return nlohmann::json{{"arm", arm_of(job).name}, {"seed", seed_of(job)}}; };
  batch::ResultsLog log =
      resume ? batch::ResultsLog::Resume(log_path, header, key_of) : batch::ResultsLog::Create(log_path, header);
  std::vector<std::vector<CurvePoint>> curves(arms.size() * seeds_n);
  for (const auto& [job, done] : log.Prior().done) curves[job] = CurveFromJson(done.result, {log_path, 0, 0});
  // The demonstrations each seed learns from, as files beside the results.
  for (int seed = 1; seed <= seeds; ++seed)
    learn::SaveDemos(demos_of(seed), dir + "/demos-seed" + std::to_string(seed) + ".demo");
  // Longest first: the hindsight arms learn 1 + replay + relabel transitions per step.
  std::vector<size_t> todo;
  for (size_t job = 0; job < curves.size(); ++job)
    if (curves[job].empty()) todo.push_back(job);
  std::stable_sort(todo.begin(), todo.end(), [&](size_t a, size_t b) {
    return arm_of(a).replay + arm_of(a).relabel > arm_of(b).replay + arm_of(b).relabel;
  });
  Progress progress(!json);
  size_t done = curves.size() - todo.size();
  hooks.started = [&](size_t job, int rank, int pid) { log.Started(job, key_of(job), rank, pid); };
  hooks.finished = [&](const batch::Finished& f) {
    curves[f.job] = CurveFromJson(f.result, {"rank " + std::to_string(f.rank), 0, 0});
    log.Finished(f.job, key_of(f.job), f.result, f.rank, f.wall_s);
    progress.Show(static_cast<double>(++done) / static_cast<double>(curves.size()), hooks.describe(f.job));
  };
  hooks.on_interrupt = "every finished run is in " + log_path + ": the same command with --resume runs only the rest";
  const auto wall_start = std::chrono::steady_clock::now();
  (void)batch::Run(todo, threads, hooks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  std::ofstream curves_csv(dir + "/curves.csv");
  curves_csv << "arm,seed,steps,sim_hours,time_ratio,failure_rate\n";
  std::map<std::string, std::vector<double>> reach;  // steps to 1.1 per seed (NaN: never)
  std::map<std::string, std::vector<double>> final_ratio, final_fail;
  std::map<std::string, std::vector<double>> reach125;  // steps to 1.25 with <= 5 % failures per seed (inf: never)
  std::map<std::string, std::vector<std::vector<CurvePoint>>> all;
  for (size_t job = 0; job < curves.size(); ++job) {
    const Arm& arm = arm_of(job);
    const std::vector<CurvePoint>& curve = curves[job];
    for (const CurvePoint& p : curve) {
      curves_csv << arm.name << "," << seed_of(job) << "," << p.steps << "," << p.sim_hours << "," << p.time_ratio
                 << "," << p.failure_rate << "\n";
    }
    const int64_t s = learn::StepsToReach(curve, 1.1);
    reach[arm.name].push_back(s < 0 ? std::nan("") : static_cast<double>(s));
    const int64_t s125 = learn::StepsToReach(curve, 1.25, 0.05);
    reach125[arm.name].push_back(s125 < 0 ? std::numeric_limits<double>::infinity() : static_cast<double>(s125));
    final_ratio[arm.name].push_back(curve.back().time_ratio);
    final_fail[arm.name].push_back(curve.back().failure_rate);
    all[arm.name].push_back(curve);
  }
  curves_csv.close();

  // Median curve per arm (every run has the same evaluation steps).
  std::ofstream median(dir + "/median.csv");
  median << "steps";
  for (const Arm& arm : arms) median << "," << arm.name << "_ratio," << arm.name << "_failure";
  median << "\n";
  const size_t points = all[arms[0].name][0].size();
  for (size_t i = 0; i < points; ++i) {
    median << all[arms[0].name][0][i].steps;
    for (const Arm& arm : arms) {
      std::vector<double> r, f;
      for (const auto& c : all[arm.name]) {
        if (i < c.size()) r.push_back(c[i].failure_rate == 1 ? 10.0 : c[i].time_ratio), f.push_back(c[i].failure_rate);
      }
      median << "," << Median(r) << "," << Median(f);
    }
    median << "\n";
  }
  median.close();

  // Table: steps to 1.1 x T*_grid (median, min..max; runs that never got there count as never).
  nlohmann::json summary = nlohmann::json::object();
  std::ostringstream table;
  table << "| arm | runs reaching 1.1 x T*_grid | steps to 1.1 x T*_grid: median | min .. max | steps to 1.25 x with "
           "<= 5 % failures: median | final ratio (median) | final failure rate (median) |\n"
        << "|---|---|---|---|---|---|---|\n";
  for (const Arm& arm : arms) {
    std::vector<double> ok;
    for (double s : reach[arm.name]) {
      if (std::isfinite(s)) ok.push_back(s);
    }
    // Median over all seeds: never-reaching runs sort last (as infinity).
    std::vector<double> with_never = reach[arm.name];
    for (double& s : with_never) {
      if (!std::isfinite(s)) s = std::numeric_limits<double>::infinity();
    }
    const double med = Median(with_never);
    const double lo = ok.empty() ? std::nan("") : *std::min_element(ok.begin(), ok.end());
    const double hi = ok.size() == with_never.size() ? *std::max_element(ok.begin(), ok.end())
                                                     : std::numeric_limits<double>::infinity();
    table << "| " << arm.name << " | " << ok.size() << "/" << seeds << " | "
          << (std::isfinite(med) ? Fixed(med, 0) : "> " + std::to_string(steps)) << " | " << Fixed(lo, 0) << " .. "
          << (std::isfinite(hi) ? Fixed(hi, 0) : "never") << " | " << Fixed(Median(reach125[arm.name]), 0) << " | "
          << Fixed(Median(final_ratio[arm.name]), 3) << " | " << Fixed(Median(final_fail[arm.name]), 3) << " |\n";
    summary[arm.name] = {{"steps_to_1_1", reach[arm.name]},
                         {"median_steps_to_1_1", JsonNumber(med)},
                         {"median_steps_to_1_25", JsonNumber(Median(reach125[arm.name]))},
                         {"final_time_ratio", final_ratio[arm.name]},
                         {"final_failure_rate", final_fail[arm.name]}};
  }
  summary["seeds"] = seeds;
  summary["steps"] = steps;
  summary["relabel"] = relabel;
  std::ostringstream md;
  md << "# Trajectory learning experiment\n\n"
     << seeds << " seeds x " << steps << " environment steps ("
     << Fixed(static_cast<double>(steps) * def.actions.duration / 3600, 1)
     << " h simulated at most), greedy policy evaluated every " << every << " steps on " << ref.optimal.size()
     << " test goals (cell centres). Demonstrations: " << demo_seconds << " s of the scripted demonstrator per seed.\n"
     << "A run reaches 1.1 x T*_grid at the first evaluation with time ratio <= 1.1 and no failures; "
     << "the 1.25 column allows up to 5 % of the test goals to fail (a usable, not yet fine-tuned policy). "
     << "Replay: 8 replayed transitions per step; hindsight: each step is also learnt for " << relabel
     << " other goals.\n\n"
     << table.str() << "\n"
     << "Fewer median steps to 1.1 x T*_grid:\n"
     << "- hindsight+demos than plain: " << SpeedUp(summary, "hindsight+demos", "plain") << "\n"
     << "- replay+demos than plain: " << SpeedUp(summary, "replay+demos", "plain") << "\n"
     << "- what the demonstrations add: replay+demos than replay " << SpeedUp(summary, "replay+demos", "replay")
     << ", hindsight+demos than hindsight " << SpeedUp(summary, "hindsight+demos", "hindsight") << "\n"
     << "Value-iteration policy on the same test: " << Fixed(ref.grid_policy.time_ratio, 3) << " x T*_grid, failures "
     << Fixed(100 * ref.grid_policy.failure_rate, 1) << "%. Wall time " << Fixed(wall, 1) << " s.\n";
  std::ofstream(dir + "/summary.md") << md.str();
  summary["wall_s"] = wall;
  std::ofstream(dir + "/summary.json") << summary.dump(2) << "\n";

  // Plot with gnuplot (Debian's gnuplot-nox): median learning curves.
  std::ofstream gp(dir + "/learning.gp");
  gp << "set terminal pngcairo size 900,700 noenhanced\nset output 'learning.png'\nset datafile separator ','\n"
     << "set multiplot layout 2,1 title 'Q-learning of point-to-point driving (median of " << seeds << " seeds)'\n"
     << "set logscale x\nset xlabel 'environment steps'\nset ylabel 'greedy time / T*_grid'\nset yrange [0.9:3]\nset "
        "grid\n"
     << "set key top right\n"
     << Plot(arms, 2) << ", 1.1 with lines dt 2 lc 'black' title '1.1'\n"
     << "set ylabel 'failure rate'\nset yrange [0:1]\n"
     << Plot(arms, 3) << "\n"
     << "unset multiplot\n";
  gp.close();
  const bool plotted = Gnuplot(dir, "learning.gp");
  if (json) {
    std::cout << summary.dump(2) << "\n";
  } else {
    std::cout << md.str() << "wrote " << dir << "/{summary.md,summary.json,runs.jsonl,curves.csv,median.csv,learning.gp"
              << (plotted ? ",learning.png" : "") << "}\n";
  }
}

// Drives a point goal (odometry frame) with `driver` for at most `limit` ticks. Arrival is judged
// outside, from ground truth.
class DriveToPoint final : public GoalModule {
 public:
  DriveToPoint(Driver& driver, const RobotSpec& robot, Vec2 goal, int limit)
      : driver_(driver), robot_(robot), goal_(goal), limit_(limit) {}
  const std::string& Name() const override { return name_; }
  Command Tick(const SensorData& data) override {
    DriveInput input;
    input.time = data.time;
    input.odometry = data.odometry;
    input.goal.kind = GoalKind::kPoint;
    input.goal.point = goal_;
    const Command command = driver_.Drive(input, robot_);
    if (++ticks_ >= limit_) status_ = ModuleStatus::kFailed, reason_ = FailReason::kTimedOut;
    return command;
  }
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return reason_; }
  void Abort() override { status_ = ModuleStatus::kFailed, reason_ = FailReason::kAborted; }
  void Arrived() { status_ = ModuleStatus::kSucceeded; }

 private:
  std::string name_ = "drive_to_point";
  Driver& driver_;
  const RobotSpec& robot_;
  Vec2 goal_;
  int limit_, ticks_ = 0;
  ModuleStatus status_ = ModuleStatus::kRunning;
  FailReason reason_ = FailReason::kNone;
};

// Drives `driver` from the origin to each test goal in an empty Box2D world (acceleration
// limits, encoder odometry, a decision every 20 ms control tick, as in navigation).
learn::Evaluation PhysicsEvaluation(const learn::ProblemDef& def, const RobotSpec& robot, Driver& driver,
                                    const learn::Reference& ref) {
  const learn::StateGrid states(def.states);
  const std::vector<Vec2> goals = learn::TestGoals(states);
  const WorldModel world = LearningWorld(robot);
  learn::Evaluation e;
  double time = 0, reference = 0, best = 0, turned = 0;
  int failures = 0, reached = 0;
  for (size_t i = 0; i < goals.size(); ++i) {
    SimRobot sim(world);
    DriveToPoint module(driver, robot, goals[i], 1000);  // 20 s
    Runner runner(sim, module);
    bool ok = false;
    double t = 0, last_heading = 0, rotation = 0;
    runner.AddObserver([&](const record::Frame& f) {
      if (Norm(f.true_pose.Position() - goals[i]) <= def.states.reach) {
        ok = true;
        t = f.time;
        module.Arrived();
        return;
      }
      rotation += std::abs(WrapAngle(f.odometry.theta - last_heading));
      last_heading = f.odometry.theta;
    });
    runner.Run();
    if (!ok) {
      ++failures;
      continue;
    }
    ++reached;
    time += t;
    turned += rotation;
    reference += ref.grid.value[states.StateOf(goals[i])];
    best += ref.optimal[i];
  }
  e.failure_rate = static_cast<double>(failures) / static_cast<double>(goals.size());
  e.time_ratio = reference > 0 ? time / reference : 0.0;
  e.mean_time = reached ? time / reached : 0.0;
  e.mean_optimal = reached ? best / reached : 0.0;
  e.mean_rotation = reached ? turned / reached : 0.0;
  return e;
}

void RunEvaluate(const std::string& qtable, const std::string& robot_name, bool json) {
  if (qtable.empty()) throw InputError({"--qtable", 0, 0}, "expected --qtable FILE");
  learn::QTable table = learn::LoadQTable(qtable);
  const learn::ProblemDef def = table.Def();
  RobotSpec robot = LoadRobot(robot_name);
  const learn::Reference ref = learn::ComputeReference(def);
  const learn::Evaluation kinematic = EvaluatePolicy(
      def, [&](int s) { return table.Best(s); }, ref.grid.value, ref.optimal);
  learn::LearnedDriver learned(table);
  CautiousDriver cautious{NavConfig{}};
  const learn::Evaluation physics = PhysicsEvaluation(def, robot, learned, ref);
  const learn::Evaluation careful = PhysicsEvaluation(def, robot, cautious, ref);
  const auto row = [](const learn::Evaluation& e) {
    return nlohmann::json{{"time_ratio", e.time_ratio},
                          {"failure_rate", e.failure_rate},
                          {"mean_time_s", e.mean_time},
                          {"mean_t_star_s", e.mean_optimal},
                          {"mean_rotation_deg", RadToDeg(e.mean_rotation)}};
  };
  if (json) {
    std::cout << nlohmann::json{{"qtable", qtable},
                                {"kinematic", row(kinematic)},
                                {"physics_learned", row(physics)},
                                {"physics_cautious", row(careful)}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "test goals: " << ref.optimal.size() << " cell centres; times / T*_grid, failures, turning per goal\n";
  const auto line = [](const char* name, const learn::Evaluation& e) {
    std::cout << "  " << name << Fixed(e.time_ratio, 3) << " x, mean " << Fixed(e.mean_time, 3) << " s, failures "
              << Fixed(100 * e.failure_rate, 1) << "%, turning " << Fixed(RadToDeg(e.mean_rotation), 0) << " deg\n";
  };
  line("kinematic, learned table:      ", kinematic);
  line("Box2D, learned driver (20 ms): ", physics);
  line("Box2D, cautious driver:        ", careful);
}

}  // namespace

void AddLearnCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "learn", "Q-learn point-to-point driving in the kinematic mode (scored against T*_grid and T*)");
  auto a = std::make_shared<LearnArgs>();
  cmd->add_option("--qtable", a->qtable, "Where to save the learned table (qtable.q format)");
  auto* steps = cmd->add_option("--steps", a->steps, "Environment steps (default 200000)")->check(CLI::PositiveNumber);
  cmd->add_option("--sim-hours", a->sim_hours, "Simulated hours of driving instead of --steps")
      ->check(CLI::PositiveNumber)
      ->excludes(steps);
  cmd->add_option("--demos", a->demos, "Demonstration files (mbl demo record)")->check(CLI::ExistingFile);
  cmd->add_option("--replay", a->replay, "Replayed transitions per environment step (0: plain Q-learning)")
      ->check(CLI::Range(0, 1000));
  cmd->add_option("--dyna", a->dyna, "Dyna planning updates per step")->check(CLI::Range(0, 1000));
  cmd->add_option("--relabel", a->relabel,
                  "Hindsight: also learn each step as the step it would have been for this many other goals")
      ->check(CLI::Range(0, 10000));
  cmd->add_option("--seed", a->seed, "Seed of the learner's random generator");
  cmd->add_option("--curve", a->curve,
                  "Write the learning curve (steps,sim_hours,time_ratio,failure_rate) to this CSV");
  cmd->add_option("--eval-every", a->eval_every, "Evaluate the greedy policy every N steps (default steps/100)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--robot", a->robot, "Robot: a .robi file or a built-in name");
  cmd->add_option("--epsilon", a->epsilon, "Exploration probability at the start")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--epsilon-steps", a->epsilon_steps, "epsilon = start / (1 + steps / this), at least 0.1")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--no-backward-sweep", a->no_backwards, "With replay: do not sweep finished episodes backwards");
  cmd->add_option("--max-speed", a->max_speed, "Cap the action grid's speed below the robot's (m/s)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--uniform-exploration", a->uniform,
                "Textbook epsilon-greedy (uniform random actions) instead of 3.2.1's three-way exploration");
  cmd->add_flag("--progressive", a->progressive, "LEARN goals from the inner rings first (dissertation 3.2.1)");
  cmd->add_option("--progressive-steps", a->progressive_steps, "With --progressive: steps until every ring is in use")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--sim", a->sim,
                "Learn in the simulator (tables/learning.mbt, LEARN goals, Box2D, empty world; --sim-hours, default "
                "0.5) instead of the kinematic mode");
  AddNoiseOptions(*cmd, a->noise, a->noise_scale);  // with --sim
  cmd->add_flag("--json", a->json, "Print the result as JSON");
  cmd->require_subcommand(0, 1);

  auto* exp = cmd->add_subcommand("experiment",
                                  "Plain Q-learning vs replay vs hindsight replay, each with and without "
                                  "demonstrations, over seeds: table and plot");
  auto seeds = std::make_shared<int>(8);
  auto exp_steps = std::make_shared<int64_t>(300000);
  auto every = std::make_shared<int64_t>(250);
  auto demo_seconds = std::make_shared<double>(60);
  auto relabel = std::make_shared<int>(128);
  auto dir = std::make_shared<std::string>();
  auto exp_json = std::make_shared<bool>(false);
  exp->add_option("--seeds", *seeds, "Seeds per arm (1..N)")->check(CLI::Range(1, 1000));
  exp->add_option("--steps", *exp_steps, "Environment steps per run")->check(CLI::PositiveNumber);
  exp->add_option("--eval-every", *every, "Evaluate every N steps")->check(CLI::PositiveNumber);
  exp->add_option("--demo-seconds", *demo_seconds, "Seconds of demonstrated driving per seed")
      ->check(CLI::Range(0.0, 3600.0));
  exp->add_option("--relabel", *relabel, "Hindsight goals per step in the hindsight arms")->check(CLI::Range(1, 10000));
  exp->add_option("-o,--output", *dir, "Output directory")->required();
  exp->add_flag("--json", *exp_json, "Print the summary as JSON");
  auto exp_jobs = std::make_shared<int>(1);
  auto exp_resume = std::make_shared<bool>(false);
  exp->add_option("--jobs", *exp_jobs, "Runs in parallel on this machine (under mpirun or srun: on each rank)")
      ->check(CLI::Range(1, 64));
  exp->add_flag("--resume", *exp_resume,
                "Continue an interrupted experiment: run only what DIR/runs.jsonl (its results log) lacks");
  exp->callback([=] {
    RunExperiment(*exp, *seeds, *exp_steps, *every, *demo_seconds, *relabel, *dir, *exp_json, *exp_jobs, *exp_resume);
  });

  auto* eval = cmd->add_subcommand(
      "eval",
      "Score a Q-table in the kinematic mode and, driving it in an empty Box2D world, against the cautious driver");
  auto eval_table = std::make_shared<std::string>();
  auto eval_json = std::make_shared<bool>(false);
  auto eval_robot = std::make_shared<std::string>("S4Y");
  eval->add_option("--qtable", *eval_table, "The table (qtable.q)")->required();
  eval->add_option("--robot", *eval_robot, "Robot: a .robi file or a built-in name");
  eval->add_flag("--json", *eval_json, "Print the result as JSON");
  eval->callback([=] { RunEvaluate(*eval_table, *eval_robot, *eval_json); });

  cmd->callback([a, exp, eval] {
    if (exp->parsed() || eval->parsed()) return;
    RunLearn(*a);
  });
}

void AddDemoCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "Demonstrations for the trajectory learner");
  cmd->require_subcommand(1);
  auto* rec = cmd->add_subcommand(
      "record", "Record the scripted demonstrator (a proportional controller snapped to the action grid)");
  auto seconds = std::make_shared<double>(60);
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<uint64_t>(1);
  auto robot = std::make_shared<std::string>("S4Y");
  rec->add_option("--seconds", *seconds, "Seconds of simulated driving")->check(CLI::Range(0.0, 1e6));
  rec->add_option("--seed", *seed, "Seed for the random goals");
  rec->add_option("--robot", *robot, "Robot: a .robi file or a built-in name");
  rec->add_option("-o,--output", *out, "Demonstration file to write")->required();
  auto demonstrator = std::make_shared<learn::Demonstrator>();
  rec->add_option("--gain", demonstrator->gain, "Turn rate per radian of goal bearing (1/s)")
      ->check(CLI::Range(0.0, 100.0));
  rec->add_option("--facing-power", demonstrator->facing_power, "Speed = max speed * cos(bearing)^this")
      ->check(CLI::Range(0.0, 20.0));
  rec->add_option("--slow-distance", demonstrator->slow_distance,
                  "Slow down in proportion within this distance of the goal (m)")
      ->check(CLI::Range(0.001, 10.0));
  rec->callback([=] {
    const learn::ProblemDef def = learn::DefaultProblem(LoadRobot(*robot));
    Rng rng(*seed);
    const auto steps = learn::RecordDemonstrations(def, *seconds, rng, *demonstrator);
    learn::SaveDemos(steps, *out);
    int reached = 0;
    double time = 0;
    for (const auto& s : steps) reached += s.outcome == learn::Outcome::kReached, time += s.time;
    std::cout << "recorded " << steps.size() << " actions, " << reached << " goals reached, " << Fixed(time, 1)
              << " s of driving: " << *out << "\n";
  });
}

}  // namespace mbl::app
