// `mbl console [SCENE]`: runs the navigation goal-module and serves the operator console (HTTP +
// Foxglove WebSocket, docs/console.md); `mbl console --replay FILE.mcap` serves a recording.
// Runs until SIGINT / SIGTERM or --exit-after seconds.
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <limits>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/console_session.h"
#include "app/record_run.h"
#include "app/sim_training.h"
#include "run/pacer.h"
#include "sim/scene_loader.h"

namespace mbl::app {

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void OnSignal(int signal) { g_signal = signal; }

}  // namespace

void AddConsoleCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("console",
                                 "Run the simulation and serve the operator console (web page + Foxglove WebSocket)");
  auto scene = AddSceneArgs(*cmd);
  auto o = std::make_shared<RunOptions>();
  o->time_limit = 1e9;  // the operator decides when it ends
  auto speed = std::make_shared<std::string>("1");
  auto server = std::make_shared<console::ServerOptions>();
  auto replay = std::make_shared<std::string>();
  auto exit_after = std::make_shared<double>(0);
  auto display_hz = std::make_shared<double>(10);
  server->web_dir = MBL_WEB_DIST;
  cmd->add_option("--module", o->module,
                  "The goal-module to run: " + CurrentRegistry().ModuleNames() +
                      " (manual driving, actions and learning are the navigation module's)")
      ->capture_default_str();
  cmd->add_option("--rules", o->rules,
                  "Behaviour table (.mbt); default: the module's own, tables/navigation.mbt (save needs a file then)");
  cmd->add_option("--config", o->config, "Navigation settings (.yaml); default: the shipped tables/navigation.yaml");
  cmd->add_option("--seed", o->seed, "Seed of the run's random generator");
  cmd->add_option("--time-limit", o->time_limit, "Simulated seconds before the goal-module times out")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--speed", *speed, "Simulated seconds per wall second: a number or 'max' (default 1: real time)");
  CLI::Option* driver = AddRunOptions(*cmd, *o);
  AddRobotOptions(*cmd, *o);
  cmd->add_option("--port", server->port, "TCP port (0: any free port; the URL printed says which)")
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--bind", server->bind,
                  "Address to listen on (default loopback only; any other needs the token the printed URL carries)");
  cmd->add_option(
      "--allow-origin", server->allow_origins,
      "A web origin besides the console's own whose pages may connect, e.g. https://app.foxglove.dev (repeatable)");
  auto out_dir = std::make_shared<std::string>(".");
  cmd->add_option("--out-dir", *out_dir,
                  "Directory that every file an operator command writes goes into (default: the working directory)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--web-dir", server->web_dir,
                  "Directory of the built web page (default: the source tree's web/dist)");
  cmd->add_option("--display-hz", *display_hz, "Most frames a second sent to the display")->check(CLI::PositiveNumber);
  cmd->add_option("--replay", *replay, "Serve this recording (mbl run --record) instead of running");
  auto learn_mode = std::make_shared<bool>(false);
  cmd->add_flag(
      "--learn", *learn_mode,
      "Watch the robot learn to drive (dissertation 3.2): tables/learning.mbt in an empty world, the Q window "
      "shows the table as it learns, Save Q table writes it (--qtable, default learned.q)");
  cmd->add_option("--exit-after", *exit_after, "Stop after this many wall-clock seconds (for tests)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([cmd, scene, o, speed, server, replay, exit_after, display_hz, learn_mode, driver, out_dir] {
    const bool ros2 = OnRos2(*o);
    if (ros2 && cmd->count("--speed") > 0)
      throw InputError({"--speed", 0, 0},
                       "a ROS 2 robot runs in its own time (mbl serve --speed sets the simulator's)");
    if (ros2 && (*learn_mode || !replay->empty()))
      throw InputError({"--robot", 0, 0}, "a ROS 2 robot is driven live: not with --learn or --replay");
    o->speed = ros2 ? std::numeric_limits<double>::infinity() : ParseSpeed(*speed);
    o->dds_domain = DomainFromEnvironment(*cmd, o->dds_domain);
    console::CheckBindAddress(server->bind);
    ConsoleSettings settings;
    settings.out_dir = *out_dir;
    settings.display_hz = *display_hz;
    settings.learn = *learn_mode;
    server->metadata_json = std::string("{\"mode\":\"") + (replay->empty() ? "live" : "replay") + "\"}";
    console::FoxgloveServer web(*server);
    settings.started = [&web] {
      std::cout << "mbl console: " << web.Url() << std::endl;
      if (!std::filesystem::is_regular_file(web.Options().web_dir + "/index.html")) {
        std::cerr << "mbl console: no web page in '" << web.Options().web_dir
                  << "' (build it: cd web && npm ci && npm run build); the WebSocket works\n";
      }
    };
    const auto start = std::chrono::steady_clock::now();
    const double limit = *exit_after;
    const auto stop = [start, limit] {
      if (g_signal) return true;
      return limit > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= limit;
    };
    g_signal = 0;
    auto old_int = std::signal(SIGINT, OnSignal);
    auto old_term = std::signal(SIGTERM, OnSignal);
    try {
      if (!replay->empty()) {
        if (!scene->scene.empty())
          throw InputError({"<command line>", 0, 0}, "give a SCENE or --replay FILE, not both");
        RunReplayConsole(web, *replay, settings, stop);
      } else {
        if (settings.learn) {
          if (!scene->scene.empty() || !o->rules.empty() || driver->count() > 0 || o->module != "find_goal") {
            throw InputError(
                {"--learn", 0, 0},
                "learning runs tables/learning.mbt in an empty world: give no SCENE, --rules, --driver or --module");
          }
          if (o->qtable.empty()) o->qtable = "learned.q";
        }
        // Over ROS 2 the scene only draws the map (and scores nothing): none unless named.
        const WorldModel world = settings.learn                 ? LearningWorld(LoadRobot("S4Y"))
                                 : ros2 && scene->scene.empty() ? WorldModel{}
                                                                : LoadScene(*scene);
        if (!settings.learn) MakeDriver(*o);  // validates --driver / --qtable before serving
        RunLiveConsole(web, *scene, world, *o, settings, stop);
      }
    } catch (...) {
      std::signal(SIGINT, old_int);
      std::signal(SIGTERM, old_term);
      throw;
    }
    web.Stop();
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
    std::cout << "mbl console: stopped" << (g_signal ? " (signal)" : "") << std::endl;
  });
}

}  // namespace mbl::app
