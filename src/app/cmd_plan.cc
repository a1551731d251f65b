// `mbl plan RECIPE.yaml [SCENE]`: the planner runs a recipe of goal-modules on one simulated
// robot and prints each step's outcome. Modules: find_goal (the red goal, by vision) and
// return_to_start (the pose where the plan started, by odometry). --record writes a recording
// that mbl why, path and replay read. Exit 0 when the plan succeeded, 1 when it failed, 2 on bad
// input.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/record_run.h"
#include "app/run_scene.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "plan/planner.h"

namespace mbl::app {

void AddPlanCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plan", "Run a recipe of goal-modules (find_goal, push_box, return_to_start, ...) and print each outcome");
  auto recipe_file = std::make_shared<std::string>();
  cmd->add_option("RECIPE", *recipe_file, "Recipe (.yaml): steps of module / on_failure / retries / time_limit_s")
      ->required();
  auto scene = AddSceneArgs(*cmd);
  auto o = std::make_shared<RunOptions>();
  auto json = std::make_shared<bool>(false);
  auto record = std::make_shared<std::string>();
  auto record_options = std::make_shared<record::RecorderOptions>();
  auto trace = std::make_shared<bool>(false);
  cmd->add_option("--rules", o->rules, "Behaviour table (.mbt); default: the shipped tables/navigation.mbt");
  cmd->add_option("--config", o->config, "Navigation settings (.yaml); default: the shipped tables/navigation.yaml");
  cmd->add_option("--seed", o->seed, "Seed of the run's random generator");
  cmd->add_option("--map-in", o->map_in, "Start from this world memory (map_server .yaml: the explorer's map, places)");
  cmd->add_option("--map-out", o->map_out, "Save the world memory at the end (map_server .yaml and .pgm)");
  cmd->add_flag(
      "--no-memory", [o](int64_t) { o->share_memory = false; },
      "Every step starts knowing nothing of the steps before (as before world memory: for comparison)");
  AddRunOptions(*cmd, *o);
  AddRobotOptions(*cmd, *o);
  AddRecordOptions(*cmd, *record, *record_options);
  cmd->add_flag("--trace", *trace, "Print every decision (time, odometry pose, rule, action, interim goal) on stderr");
  cmd->add_flag("--json", *json, "Print the outcomes as JSON");
  cmd->callback([cmd, recipe_file, scene, o, json, record, record_options, trace] {
    o->recipe = *recipe_file;
    const WorldModel world = RobotRunWorld(*cmd, *scene, *o, "max");
    SceneRun run(world, *o);
    const std::unique_ptr<RunRecorder> recorder = RecordRun(run, *record, *scene, world, *o, *record_options);
    if (*trace) run.GetRunner().AddObserver(TraceTo(std::cerr));
    run.Run();
    if (recorder) recorder->Close();
    const PlanResult& result = run.Plan()->Result();
    nlohmann::json ros2;
    ReportRos2(run, &ros2);
    // Ground truth where the robot has it (the simulator; a served one's ground_truth/odom).
    const RunResult scored = run.Result();
    const std::optional<GroundTruth> truth = run.GetRunner().Truth();
    const double goal_distance = scored.goal_distance;
    const double start_distance = truth ? Norm(world.start.Position() - truth->pose.Position()) : -1;
    const auto metres = [](double m) { return m < 0 ? nlohmann::json(nullptr) : nlohmann::json(m); };
    if (*json) {
      nlohmann::json out = {{"succeeded", result.succeeded},
                            {"seed", o->seed},
                            {"collisions", scored.collisions},
                            {"ground_truth_goal_distance_m", metres(goal_distance)},
                            {"ground_truth_start_distance_m", metres(start_distance)}};
      if (run.Ros2()) out["ros2"] = ros2["ros2"];
      out["steps"] = nlohmann::json::array();
      for (const StepOutcome& s : result.outcomes) {
        out["steps"].push_back({{"module", s.module},
                                {"attempt", s.attempt},
                                {"status", StatusName(s.status)},
                                {"reason", s.reason_text},
                                {"start_time_s", s.start_time},
                                {"end_time_s", s.end_time}});
      }
      std::cout << out.dump(2) << "\n";
    } else {
      for (const StepOutcome& s : result.outcomes) {
        std::printf("%-16s attempt %d: %s%s%s at %.1f s (took %.1f s)\n", s.module.c_str(), s.attempt,
                    StatusName(s.status), s.reason_text.empty() ? "" : " ", s.reason_text.c_str(), s.end_time,
                    s.end_time - s.start_time);
      }
      std::printf("plan %s", result.succeeded ? "succeeded" : "failed");
      if (start_distance >= 0) std::printf("; robot truly %.2f m from the start", start_distance);
      if (goal_distance >= 0) std::printf(", %.2f m from the goal", goal_distance);
      std::printf("\n");
    }
    ExitCode() = result.succeeded ? 0 : 1;
  });
}

}  // namespace mbl::app
