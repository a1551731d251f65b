#pragma once
// Each `mbl` subcommand lives in its own cmd_*.cc and is added to the app here.
// A command's callback throws mbl::InputError for bad input (exit 2) or returns its exit code
// through `ExitCode`.
#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

namespace mbl {
struct WorldModel;
}

namespace mbl::record {
struct RecorderOptions;
}  // namespace mbl::record

namespace mbl::app {

struct RunOptions;
struct RunResult;
struct SceneArgs;
class SceneRun;

/// Where a subcommand's callback leaves the process exit code.
int& ExitCode();

void AddCheckCommand(CLI::App& app);
void AddSelectCommand(CLI::App& app);
void AddMonitorsCommand(CLI::App& app);
void AddActionsCommand(CLI::App& app);
void AddModulesCommand(CLI::App& app);
void AddRunCommand(CLI::App& app);
void AddEvalCommand(CLI::App& app);
void AddWhyCommand(CLI::App& app);
void AddPathCommand(CLI::App& app);
void AddReplayCommand(CLI::App& app);
void AddExportCommand(CLI::App& app);
void AddPlanCommand(CLI::App& app);
void AddSceneCommand(CLI::App& app);
void AddDrawCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddDriveCommand(CLI::App& app);
void AddPerceiveCommand(CLI::App& app);
void AddLearnCommand(CLI::App& app);
void AddDemoCommand(CLI::App& app);
void AddConsoleCommand(CLI::App& app);
void AddServeCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);

/// A run's result as `run --json` and `eval --json`'s runs_detail have it in common (status,
/// reason, times, path, collisions, decisions, seed, pose errors, ground-truth distances; null
/// for what the run has none of).
nlohmann::json RunResultFields(const RunResult& result);

/// The options of the commands that run the navigation goal-module: --driver and --qtable (the
/// rules controller's trajectory driver) and --camera-latency, into `options`; returns --driver.
CLI::Option* AddRunOptions(CLI::App& cmd, RunOptions& options);
/// --noise PROFILE and --noise-scale K (run, eval, plan, console: through AddRunOptions; learn --sim).
void AddNoiseOptions(CLI::App& cmd, std::string& profile, double& scale);
/// --robot sim|ros2[:PROFILE], --domain D and --dds-interface IF (run): into `options`.
void AddRobotOptions(CLI::App& cmd, RunOptions& options);
/// --domain and --dds-interface alone (serve), into their places.
void AddDdsOptions(CLI::App& cmd, uint32_t& domain, std::string& interface);
/// ROS_DOMAIN_ID's domain when --domain was not given (InputError when it is not 0..232).
uint32_t DomainFromEnvironment(const CLI::App& cmd, uint32_t domain);
/// The world of a run on `options.robot`: the scene's; over ROS 2 an empty one unless a scene is
/// named (it then only scores the run). Sets the speed (refused over ROS 2), the domain (from
/// ROS_DOMAIN_ID) and, over ROS 2, Ctrl-C's handler (it stops the robot).
WorldModel RobotRunWorld(const CLI::App& cmd, const SceneArgs& scene, RunOptions& options, const std::string& speed);
/// After a run over ROS 2: stops the robot, prints the command latency, and adds it to `json`.
void ReportRos2(SceneRun& run, nlohmann::json* json);
/// --record FILE and --record-camera render|jpeg|raw (run, plan).
void AddRecordOptions(CLI::App& cmd, std::string& path, record::RecorderOptions& options);

}  // namespace mbl::app
