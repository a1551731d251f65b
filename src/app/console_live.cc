// The live console session: the navigation run on the calling thread, operator commands applied
// between ticks (docs/console.md).
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/builtins.h"
#include "app/console_mode.h"
#include "app/console_qwindow.h"
#include "app/console_session.h"
#include "app/record_run.h"
#include "app/sim_training.h"
#include "learn/demo.h"
#include "learn/kinematics.h"
#include "learn/learning_driver.h"
#include "learn/qtable.h"
#include "record/frame.h"
#include "record/trace.h"
#include "ros2/ros2_robot.h"
#include "run/runner.h"
#include "sim/builtin_files.h"

namespace mbl::app {

void SessionMailbox::Post(console::ClientMessage message) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(message));
  }
  cv_.notify_all();
}

void SessionMailbox::Wake() { cv_.notify_all(); }

std::deque<console::ClientMessage> SessionMailbox::Take(std::chrono::steady_clock::time_point deadline,
                                                        const std::function<bool()>& stop) {
  std::unique_lock lock(mutex_);
  // Wake at least every 50 ms to look at `stop` (a signal handler cannot notify).
  const auto limit = std::min(deadline, std::chrono::steady_clock::now() + std::chrono::milliseconds(50));
  cv_.wait_until(lock, limit, [&] { return !queue_.empty() || stop(); });
  std::deque<console::ClientMessage> out;
  out.swap(queue_);
  return out;
}

void SessionMailbox::Keep(uint32_t channel, uint64_t time_ns, std::string payload) {
  std::lock_guard lock(mutex_);
  latest_[channel] = {time_ns, std::move(payload)};
}

bool SessionMailbox::Latest(uint32_t channel, uint64_t& time_ns, std::string& payload) const {
  std::lock_guard lock(mutex_);
  const auto it = latest_.find(channel);
  if (it == latest_.end()) return false;
  time_ns = it->second.first;
  payload = it->second.second;
  return true;
}

StopServer::~StopServer() { server.Stop(); }

std::string ConfinedPath(const std::string& out_dir, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path relative(name);
  if (name.empty()) throw std::invalid_argument("give a file name");
  if (relative.is_absolute() || relative.has_root_name() || relative.has_root_directory()) {
    throw std::invalid_argument("'" + name + "': give a name relative to the output directory, not an absolute path");
  }
  for (const fs::path& part : relative) {
    if (part == "..")
      throw std::invalid_argument("'" + name + "': '..' is not allowed (files stay in the output directory)");
  }
  // A symlink inside the directory could still point out of it.
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(out_dir), ec);
  const fs::path target = fs::weakly_canonical(fs::absolute(out_dir) / relative, ec);
  const auto [end, at] = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
  if (ec || end != root.end()) throw std::invalid_argument("'" + name + "' leads out of the output directory");
  return (fs::path(out_dir) / relative).string();
}

bool HandleCommand(console::FoxgloveServer& server, console::EchoBox& echo, const console::ClientMessage& m,
                   const std::function<void(const console::CommandArgs&)>& execute) {
  if (m.topic != "/command") {
    server.SendStatus(m.client, 2, "messages on '" + m.topic + "' are not understood (publish commands on /command)");
    return false;
  }
  std::string what;
  try {
    const console::CommandArgs a = console::CommandArgs::Parse(m.payload);
    what = a.Name();
    execute(a);
  } catch (const std::exception& e) {
    const std::string text = "error: " + std::string(what.empty() ? "" : what + ": ") + e.what();
    echo.Add(text);
    server.SendStatus(m.client, 2, text);
  }
  return true;
}

namespace {

using Clock = std::chrono::steady_clock;

std::string Fixed(double v, int digits = 2) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << v;
  return s.str();
}

// The scene as it truly is, for the page's world view (the robot's map is in odometry).
nlohmann::json WorldJson(const WorldModel& w) {
  nlohmann::json walls = nlohmann::json::array();
  for (const Wall& wall : w.walls) walls.push_back({wall.a.x, wall.a.y, wall.b.x, wall.b.y});
  nlohmann::json objects = nlohmann::json::array();
  for (const WorldObject& o : w.objects) {
    char colour[8];
    std::snprintf(colour, sizeof colour, "#%02x%02x%02x", o.colour[0], o.colour[1], o.colour[2]);
    objects.push_back({{"kind", ObjectKindName(o.kind)},
                       {"x", o.pose.x},
                       {"y", o.pose.y},
                       {"phi", o.pose.theta},
                       {"radius", o.radius},
                       {"colour", colour}});
  }
  return {{"width", w.width},
          {"height", w.height},
          {"walls", walls},
          {"objects", objects},
          {"target",
           w.target ? nlohmann::json{{"x", w.target->centre.x}, {"y", w.target->centre.y}, {"radius", w.target->radius}}
                    : nlohmann::json(nullptr)},
          {"start", {w.start.x, w.start.y, w.start.theta}}};
}

// The page's view wedge, goal view and pad limits.
nlohmann::json RobotJson(const RobotSpec& r) {
  return {{"name", r.name},
          {"hfov", r.camera ? nlohmann::json(r.camera->hfov) : nlohmann::json(nullptr)},
          {"max_speed", r.max_speed},
          {"max_turn", r.max_turn}};
}

class LiveSession {
 public:
  LiveSession(console::FoxgloveServer& server, const SceneArgs& scene, const WorldModel& world,
              const RunOptions& options, const ConsoleSettings& settings)
      : server_(server),
        scene_(scene),
        world_(world),
        options_(options),
        settings_(settings),
        type_(&FindModuleType(options.module)),
        navigation_(settings.learn || options.module == "find_goal"),
        table_(settings.learn ? LearningTable() : LoadModuleTable(*type_, options.rules)),
        config_(settings.learn ? LearningConfig()
                : navigation_  ? LoadNavigationConfig(options.config)
                               : NavConfig{}),
        monitors_(MonitorsToJson(table_.schema())),
        world_json_(WorldJson(world)),
        actions_(ActionsToJson(*table_.vocabulary().actions)) {
    config_.time_limit = options.time_limit;
    if (OnRos2(options)) {  // one robot for the whole session: a real one cannot be put back
      ros2_ = MakeRos2Robot(options);
      ros2_->WaitForTopics();
      spec_ = ros2_->Spec();
    }
    channels_ = console::AddConsoleChannels(server_, false);
    server_.OnClientMessage([this](const console::ClientMessage& m) { mailbox_.Post(m); });
    server_.OnSubscribe([this](uint64_t client, uint32_t channel) {
      uint64_t t = 0;
      std::string payload;
      if (mailbox_.Latest(channel, t, payload)) server_.PublishTo(client, channel, t, payload);
    });
    if (settings_.learn) {
      learn::LearnParams params;
      params.replay = 8;
      learner_ = std::make_unique<learn::QLearner>(learn::DefaultProblem(spec_), params, options_.seed);
    } else if (options_.driver == "learned" && navigation_) {
      qtable_ = LoadDriverTable(options_.qtable);
    }
    Restart();
  }

  void Run(const std::function<bool()>& stop) {
    server_.Start();
    if (settings_.started) settings_.started();
    echo_.Add("live run: " + (world_.files.empty() ? std::string("built-in scene") : world_.files.front()) + ", seed " +
              std::to_string(options_.seed) + ", rules " + RulesName());
    PublishState();
    const auto display_period =
        std::chrono::duration<double>(settings_.display_hz > 0 ? 1.0 / settings_.display_hz : 0.1);
    while (!stop()) {
      // The next tick is due when the wall clock catches up with simulated time (--speed).
      Clock::time_point due = Clock::now();
      const bool idle = !mode_.Ticks() || (ros2_ && runner_->Finished());
      // A paused (or finished) real robot is told to stand still rather than left driving.
      if (ros2_ && idle != ros2_idle_) {
        if (idle) ros2_->Stop();
        ros2_idle_ = idle;
      }
      if (!idle && std::isfinite(options_.speed)) {
        due = wall_ref_ + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>((runner_->Data().time - sim_ref_) / options_.speed));
      }
      if (idle || Clock::now() < due) {
        for (const console::ClientMessage& m :
             mailbox_.Take(idle ? Clock::now() + std::chrono::milliseconds(50) : due, stop)) {
          Handle(m);
        }
        if (state_dirty_) PublishState();
        if (idle || Clock::now() < due) continue;
      } else {
        // Running flat out: still take the commands without waiting.
        for (const console::ClientMessage& m : mailbox_.Take(Clock::now(), [] { return true; })) Handle(m);
      }
      Tick();
      if (Clock::now() - last_display_ >= display_period) Display();
    }
    // No more callbacks into this session once it returns.
    server_.Stop();
    if (recorder_) recorder_->Close();
  }

 private:
  // The table's file: --rules, or the module's own (builtin:... for the shipped ones).
  std::string RulesFile() const {
    if (!options_.rules.empty()) return options_.rules;
    return learner_ ? std::string(kBuiltinPrefix) + "tables/learning.mbt" : type_->rules;
  }
  std::string RulesName() const {
    const std::string file = RulesFile();
    return file.rfind(kBuiltinPrefix, 0) == 0 ? "built-in " + file.substr(std::string_view(kBuiltinPrefix).size())
                                              : file;
  }

  void Restart() {
    runner_.reset();  // it refers to the robot and module below
    rng_ = std::make_unique<Rng>(options_.seed);
    if (ros2_) {
      ros2_->Stop();
      robot_ = ros2_.get();
    } else {
      sim_ = std::make_unique<SimRobot>(world_, SimOptions(options_, world_), *rng_);
      robot_ = sim_.get();
    }
    nav_ = nullptr;
    module_.reset();
    learning_driver_ = nullptr;
    if (navigation_) {
      std::unique_ptr<Driver> driver;
      if (learner_) {  // the learner (and what it learnt) outlives a reset
        auto d = std::make_unique<learn::LearningDriver>(*learner_, Id(NavAction::kLearn));
        learning_driver_ = d.get();
        driver = std::move(d);
      } else {
        driver = MakeDriver(options_);
      }
      auto nav = std::make_unique<NavigationModule>(learner_ ? "learn" : "find_goal", spec_, table_, config_, NavGoal{},
                                                    *rng_, std::move(driver));
      nav_ = nav.get();
      module_ = std::move(nav);
    } else {  // another registered goal-module, made by its type as `mbl run --module` makes it
      const std::map<std::string, std::string> module_options = ModuleOptions(options_);
      module_ = type_->make({options_.module, spec_, table_, *rng_, options_.time_limit, nullptr, nullptr,
                             options_.config, module_options});
    }
    runner_ = std::make_unique<Runner>(*robot_, *module_);
    runner_->AddObserver([this](const record::Frame& f) { OnFrame(f); });
    path_.Clear();
    mode_.Reset();
    camera_pending_ = false;
    decisions_.clear();
    decisions_dropped_ = 0;
    last_executed_.reset();
    goal_setter_.reset();
    last_display_ = Clock::time_point{};  // the first frame is displayed
    ResetPacing();
  }

  void ResetPacing() {
    wall_ref_ = Clock::now();
    sim_ref_ = runner_->Data().time;
  }

  void Tick() {
    if (!nav_) {  // a module without the navigation's live hooks: paused, it waits (step: one tick)
      stepped_ = step_;
      executes_ = true;
      step_ = false;
      if (!mode_.Executes() && !stepped_) return;
      runner_->Step();
      return;
    }
    const bool execute = mode_.Executes();
    nav_->SetExecute(execute);
    nav_->SetManualCommand(
        mode_.Manual() && manual_drive_ ? std::optional<Command>(Command{manual_v_, manual_omega_, {}}) : std::nullopt);
    stepped_ = step_;
    executes_ = execute || step_;
    if (step_) nav_->ExecuteNextDecision();
    step_ = false;
    runner_->Step();
  }

  // The tick's frame: shown, recorded, and noted for the rule in control and the echo.
  void OnFrame(const record::Frame& f) {
    frame_ = f;
    frame_.camera_pixels = frame_.edge_pixels = {};  // valid only during this call: copied below
    if (recorder_) {
      try {
        recorder_->Observe(f);
        ++recorded_frames_;
        state_dirty_ = state_dirty_ || recorded_frames_ % 20 == 0;
      } catch (const std::exception& e) {
        echo_.Add(std::string("error: recording to ") + record_file_ + " stopped: " + e.what());
        recorder_.reset();
        state_dirty_ = true;
      }
    }
    if (recorder_) Demonstrate(f);
    if (f.camera && !f.camera_pixels.empty()) {
      const record::PixelView& c = f.camera_pixels;
      camera_.width = c.width;
      camera_.height = c.height;
      camera_.rgb.assign(c.data, c.data + static_cast<size_t>(c.width) * static_cast<size_t>(c.height) * 3);
      const record::PixelView& e = f.edge_pixels;
      edges_ = e.empty() ? cv::Mat() : cv::Mat(e.height, e.width, CV_8UC1, const_cast<uint8_t*>(e.data)).clone();
      camera_time_ = f.time;
      camera_pending_ = true;
    }
    if (learner_ && Clock::now() - last_q_ >= std::chrono::seconds(1)) {
      last_q_ = Clock::now();
      qtable_json_ = nullptr;  // rebuilt from the learner on the next state
      state_dirty_ = true;
    }
    path_.Add(f.time, f.true_pose);
    const Decision& d = f.decision;
    if (d.chosen >= 0) NoteDecision(f.time, d.chosen, executes_);
    if (executes_ && d.chosen >= 0 && f.action != "-") {
      echo_.Add(record::TraceLine(f));
      state_dirty_ = true;
    } else if (stepped_) {
      echo_.Add("step: no rule chosen at t=" + Fixed(f.time));
      state_dirty_ = true;
    }
    if (module_->Status() != ModuleStatus::kRunning) {
      mode_.Finish();
      const std::string outcome = std::string("run ") + StatusName(module_->Status()) +
                                  (module_->Reason() == FailReason::kNone ? "" : " (" + module_->ReasonText() + ")") +
                                  " at t=" + Fixed(f.time) + " s";
      std::cout << "mbl console: " << outcome << std::endl;  // (the terminal hears it too)
      echo_.Add(outcome + " (reset to run again)");
      state_dirty_ = true;
      Display();
    }
  }

  /// While recording in manual mode, driving towards a point interim goal: demonstrations.
  void Demonstrate(const record::Frame& f) {
    if (!demos_ || !nav_) return;
    const InterimGoal& g = nav_->State().goal;
    const bool driving = mode_.Manual() && manual_drive_ && g.kind == GoalKind::kPoint;
    demos_->Observe(f.time, driving ? std::optional<Vec2>(f.odometry.ToLocal(g.point)) : std::nullopt,
                    {f.command.v, f.command.omega});
  }

  /// A decision a tick took: the display shows every one, though it gets at most display_hz
  /// frames a second while a decision lasts one tick.
  void NoteDecision(double time, int rule, bool executed) {
    if (decisions_.size() >= kMaxNotedDecisions) {
      decisions_.erase(decisions_.begin());
      ++decisions_dropped_;
    }
    if (!nav_) {
      decisions_.push_back({time, rule, table_.rule(rule).action, executed});
      if (executed && table_.rule(rule).action != "-") last_executed_ = decisions_.back();
      return;
    }
    const int action = nav_->GetSelector().ActionId(rule);
    decisions_.push_back({time, rule, std::string(ActionName(action)), executed});
    if (!executed || action == Id(NavAction::kContinue)) return;
    last_executed_ = decisions_.back();
    // The rule in control is the one whose action set the interim goal being pursued: a later
    // rule that leaves the goal as it is (a camera action, say) does not take over.
    const InterimGoal& g = nav_->State().goal;
    if (g.kind != GoalKind::kNone && g.set_time == time && g.action == action) goal_setter_ = decisions_.back();
  }

  /// The display's extra fields (docs/console.md): the rule in control, the decisions since the
  /// last display frame, the collision counts. Not recorded: a recording has every frame.
  std::string DisplayExtras() {
    nlohmann::json decisions = nlohmann::json::array();
    for (const NotedDecision& n : decisions_) {
      decisions.push_back({{"time", n.time}, {"rule", n.rule}, {"action", n.action}, {"executed", n.executed}});
    }
    nlohmann::json in_control = nullptr;
    const InterimGoal g = nav_ ? nav_->State().goal : InterimGoal{};
    const bool running = goal_setter_ && g.kind != GoalKind::kNone && g.set_time == goal_setter_->time;
    if (const auto& n = running ? goal_setter_ : last_executed_) {
      in_control = {{"rule", n->rule}, {"action", n->action}, {"since", n->time}, {"running", running}};
    }
    const CollisionCounts c = sim_ ? sim_->Sim().Collisions() : CollisionCounts{};
    const nlohmann::json extras = {{"in_control", in_control},
                                   {"decisions", decisions},
                                   {"decisions_dropped", decisions_dropped_},
                                   {"collisions", {{"walls", c.walls}, {"objects", c.objects}}}};
    decisions_.clear();
    decisions_dropped_ = 0;
    return extras.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  }

  void Display() {
    last_display_ = Clock::now();
    const uint64_t t = record::LogTime(frame_.time);
    record::FrameToJson(frame_, text_);
    Send(channels_.frame, t, console::WithWallTime(console::WithFields(text_, DisplayExtras()), console::WallTimeMs()));
    record::MapToJson(frame_, text_);
    Send(channels_.map, t, text_);
    if (camera_pending_) {
      camera_pending_ = false;
      const uint64_t ct = record::LogTime(camera_time_);
      if (server_.HasSubscribers(channels_.camera) && camera_.width > 0) {
        record::RawImageToJson(camera_time_, "camera", camera_.width, camera_.height, "rgb8",
                               std::string_view(reinterpret_cast<const char*>(camera_.rgb.data()), camera_.rgb.size()),
                               text_);
        Send(channels_.camera, ct, text_);
      }
      if (server_.HasSubscribers(channels_.edges) && !edges_.empty() && edges_.isContinuous()) {
        record::RawImageToJson(camera_time_, "camera", edges_.cols, edges_.rows, "mono8",
                               std::string_view(reinterpret_cast<const char*>(edges_.data), edges_.total()), text_);
        Send(channels_.edges, ct, text_);
      }
    }
    server_.BroadcastTime(t);
    if (state_dirty_) PublishState();
  }

  void Send(uint32_t channel, uint64_t t, const std::string& payload) {
    server_.Publish(channel, t, payload);
    mailbox_.Keep(channel, t, payload);
  }

  nlohmann::json QTableJson() const;

  void PublishState() {
    state_dirty_ = false;
    nlohmann::json s = {
        {"mode", "live"},
        {"run_mode", RunModeName(mode_.Mode())},
        {"manual", mode_.Manual()},
        {"paused", mode_.Paused()},
        {"frozen", mode_.Frozen()},
        {"finished", mode_.Finished()},
        {"recording", recorder_ != nullptr},
        {"recorded_frames", recorded_frames_},
        {"record_file", record_file_},
        {"unsaved", unsaved_},
        {"rules_file", RulesFile()},
        {"monitors", monitors_},
        {"rules", console::RulesJson(table_)},
        {"actions", actions_},
        {"echo", echo_.Json()},
        {"frame_count", runner_->Ticks()},
        {"time", runner_->Data().time},
        {"speed", std::isfinite(options_.speed) ? nlohmann::json(options_.speed) : nlohmann::json("max")},
        {"status", StatusName(module_->Status())},
        {"drive", {{"v", manual_v_}, {"omega", manual_omega_}}},
        {"qtable", QTableJson()},
        {"robot", RobotJson(spec_)},
        {"world", world_json_},
        {"wall_time_ms", console::WallTimeMs()}};
    Send(channels_.console, record::LogTime(runner_->Data().time),
         s.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }

  void Handle(const console::ClientMessage& m) {
    const bool command = HandleCommand(server_, echo_, m, [&](const console::CommandArgs& a) {
      echo_.Add("> " + m.payload.substr(0, 200));
      echo_.Add(Execute(a));
    });
    state_dirty_ = state_dirty_ || command;
  }

  int RuleIndex(const console::CommandArgs& a) const {
    const int64_t i = a.Int("index");
    if (i < 0 || i >= table_.size()) {
      throw std::invalid_argument("no rule " + std::to_string(i) + " (the table has " + std::to_string(table_.size()) +
                                  ")");
    }
    return static_cast<int>(i);
  }

  // An edited copy of the table becomes the module's and the console's, or neither's (a module
  // that cannot take a new table while it runs: GoalModule::SetTable).
  void Apply(RuleTable edited) {
    if (!module_->SetTable(edited)) {
      throw std::invalid_argument("goal-module '" + options_.module + "' cannot take rule edits while it runs");
    }
    table_ = std::move(edited);
    unsaved_ = true;
  }

  std::string Execute(const console::CommandArgs& a) {
    const std::string& cmd = a.Name();
    for (const CommandDef& c : kCommands) {
      if (cmd == c.name) return (this->*c.handler)(a);
    }
    if (cmd == "seek" || cmd == "timeline")
      throw std::invalid_argument("only in replay mode (mbl console --replay FILE.mcap)");
    std::string known;
    for (const CommandDef& c : kCommands) known += (known.empty() ? "" : ", ") + std::string(c.name);
    throw std::invalid_argument("unknown command '" + cmd + "' (" + known + ")");
  }

  std::string CmdManual(const console::CommandArgs& a) {
    if (!nav_ && a.Bool("on")) {
      throw std::invalid_argument("manual driving is the navigation module's (goal-module '" + options_.module + "')");
    }
    mode_.SetManual(a.Bool("on"));
    manual_v_ = manual_omega_ = 0;
    manual_drive_ = mode_.Manual();
    return mode_.Manual() ? "manual mode: rules are shown, not executed; drive or perform actions"
                          : "manual mode off: rules drive";
  }

  std::string CmdDrive(const console::CommandArgs& a) {
    if (!mode_.Manual()) throw std::invalid_argument("drive needs manual mode (manual on first)");
    const double v = a.Number("v"), omega = a.Number("omega");
    const RobotSpec& spec = spec_;
    manual_v_ = std::clamp(v, -spec.max_speed, spec.max_speed);
    manual_omega_ = std::clamp(omega, -spec.max_turn, spec.max_turn);
    manual_drive_ = true;
    std::string out = "drive v=" + Fixed(manual_v_) + " m/s omega=" + Fixed(manual_omega_) + " rad/s";
    if (manual_v_ != v || manual_omega_ != omega) out += " (clamped to the robot's limits)";
    return out;
  }

  std::string CmdAction(const console::CommandArgs& a) {
    if (!mode_.Manual()) throw std::invalid_argument("actions are performed in manual mode (manual on first)");
    const std::string name = a.String("name");
    const std::optional<int> id = NavigationActions().Find(name);
    if (!id) throw std::invalid_argument("unknown action '" + name + "' (mbl actions lists them)");
    const bool effect = nav_->PerformAction(*id);
    manual_drive_ = false;  // the driver pursues the interim goal the action set
    manual_v_ = manual_omega_ = 0;
    return "action " + name + (effect ? ": done" : ": no effect in this situation");
  }

  std::string CmdPause(const console::CommandArgs& a) {
    mode_.SetPaused(a.Bool("on"));
    return mode_.Paused() ? "paused: rules are evaluated and shown, not executed (step sends one)" : "resumed";
  }

  std::string CmdStep(const console::CommandArgs&) {
    mode_.CheckStep();
    step_ = true;
    return "step: the next decision is executed";
  }

  std::string CmdFreeze(const console::CommandArgs& a) {
    mode_.SetFrozen(a.Bool("on"));
    ResetPacing();
    return mode_.Frozen() ? "frozen: the simulation is stopped" : "unfrozen";
  }

  std::string CmdReset(const console::CommandArgs&) {
    std::string out = "reset: the run restarts from its first frame (seed " + std::to_string(options_.seed) + ")";
    if (recorder_) out += "; " + StopRecording();
    recorded_frames_ = 0;
    Restart();
    return out;
  }

  std::string CmdRecord(const console::CommandArgs& a) {
    if (!a.Bool("on")) {
      if (!recorder_) throw std::invalid_argument("not recording");
      return StopRecording();
    }
    if (recorder_) throw std::invalid_argument("already recording to " + record_file_);
    if (learner_)
      throw std::invalid_argument("recordings are of navigation runs; learning mode saves the Q-table instead");
    const std::string file = ConfinedPath(
        settings_.out_dir,
        a.StringOr("file", "console-" + std::to_string(getpid()) + "-" + std::to_string(++recordings_) + ".mcap"));
    RunOptions o = options_;
    if (unsaved_) {  // the recording attaches the table as it is now
      o.rules = (std::filesystem::temp_directory_path() / ("mbl-console-" + std::to_string(getpid()) + "-rules.mbt"))
                    .string();
      table_.SaveTo(o.rules);
    }
    recorder_ = std::make_unique<RunRecorder>(file, scene_, world_, o);
    record_file_ = file;
    recorded_frames_ = 0;
    demos_.emplace(qtable_ ? qtable_->Def() : learn::DefaultProblem(spec_));
    return "recording every tick to " + file;
  }

  std::string CmdWritePath(const console::CommandArgs& a) {
    const std::string file = ConfinedPath(settings_.out_dir, a.String("file"));
    WritePathSvg(world_, path_.Points(), file);
    return "wrote the path driven so far to " + file;
  }

  std::string CmdRuleAdd(const console::CommandArgs& a) {
    const Rule rule = RuleTable::ParseCommand(a.String("text"), a.Support(), table_.vocabulary());
    RuleTable edited = table_;
    const int index = edited.Add(rule);
    Apply(std::move(edited));
    return "added rule #" + std::to_string(index) + ": " + FormatRule(table_.rule(index));
  }

  std::string CmdRuleSet(const console::CommandArgs& a) {
    const int index = RuleIndex(a);
    const int64_t level = a.Int("level");
    const std::string weight =
        a.Has("weight") && a.String("weight").size() ? a.String("weight") : FormatWeight(table_.rule(index).weight);
    const Rule parsed = RuleTable::ParseCommand(table_.rule(index).action + " " + std::to_string(level) + " " + weight,
                                                {}, table_.vocabulary());
    RuleTable edited = table_;
    edited.SetLevelAndWeight(index, parsed.level, parsed.weight);
    Apply(std::move(edited));
    return "rule #" + std::to_string(index) + ": " + FormatRule(table_.rule(index));
  }

  std::string CmdRuleMove(const console::CommandArgs& a) {
    const int index = RuleIndex(a);
    const int64_t delta = a.Int("delta");
    if (delta != -1 && delta != 1) throw std::invalid_argument("delta must be -1 (up) or +1 (down)");
    RuleTable edited = table_;
    const int to = edited.Move(index, static_cast<int>(delta));
    Apply(std::move(edited));
    return "rule #" + std::to_string(index) + " is now #" + std::to_string(to);
  }

  std::string CmdSave(const console::CommandArgs& a) {
    // The table named on the command line is the operator's; any other goes to the output directory.
    std::string file = a.Has("file") ? ConfinedPath(settings_.out_dir, a.String("file")) : options_.rules;
    if (file.empty()) {
      throw std::invalid_argument(
          "the built-in table cannot be overwritten: give a file ({\"cmd\":\"save\",\"file\":\"my.mbt\"})");
    }
    table_.SaveTo(file);
    options_.rules = file;
    unsaved_ = false;
    return "saved " + std::to_string(table_.size()) + " rules to " + file;
  }

  std::string CmdQtableSave(const console::CommandArgs& a) {
    if (!learner_ && !qtable_)
      throw std::invalid_argument("no Q-table: run with --learn, or --driver learned --qtable FILE");
    const std::string file = a.Has("file") ? ConfinedPath(settings_.out_dir, a.String("file")) : options_.qtable;
    if (file.empty()) throw std::invalid_argument("give a file ({\"cmd\":\"qtable_save\",\"file\":\"q.q\"})");
    const learn::QTable& table = learner_ ? learner_->Table() : *qtable_;
    learn::SaveQTable(table, file);
    return "saved the Q-table (" + std::to_string(table.trained_steps) + " steps learnt) to " + file;
  }

  using Handler = std::string (LiveSession::*)(const console::CommandArgs&);
  struct CommandDef {
    const char* name;
    Handler handler;
  };
  // The commands (docs/console.md), in the order the "unknown command" message lists them.
  static constexpr CommandDef kCommands[] = {
      {"manual", &LiveSession::CmdManual},
      {"drive", &LiveSession::CmdDrive},
      {"action", &LiveSession::CmdAction},
      {"pause", &LiveSession::CmdPause},
      {"step", &LiveSession::CmdStep},
      {"freeze", &LiveSession::CmdFreeze},
      {"reset", &LiveSession::CmdReset},
      {"record", &LiveSession::CmdRecord},
      {"write_path", &LiveSession::CmdWritePath},
      {"rule_add", &LiveSession::CmdRuleAdd},
      {"rule_set", &LiveSession::CmdRuleSet},
      {"rule_move", &LiveSession::CmdRuleMove},
      {"save", &LiveSession::CmdSave},
      {"qtable_save", &LiveSession::CmdQtableSave},
  };

  std::string StopRecording() {
    recorder_->Close();
    recorder_.reset();
    const std::vector<learn::DemoStep> steps = demos_ ? demos_->Take() : std::vector<learn::DemoStep>{};
    demos_.reset();
    std::string out = "recorded " + std::to_string(recorded_frames_) + " frames to " + record_file_;
    if (!steps.empty()) {
      const std::string file = std::filesystem::path(record_file_).replace_extension(".demos").string();
      learn::SaveDemos(steps, file);
      out += " and " + std::to_string(steps.size()) + " demonstration steps to " + file + " (mbl learn --demos)";
    }
    return out;
  }

  console::FoxgloveServer& server_;
  SceneArgs scene_;
  const WorldModel& world_;
  RunOptions options_;
  ConsoleSettings settings_;
  const ModuleType* type_;
  bool navigation_;  // the navigation module (find_goal, or learning): every live hook
  RuleTable table_;
  NavConfig config_;
  nlohmann::json monitors_, world_json_, actions_;
  std::optional<learn::QTable> qtable_;
  std::unique_ptr<learn::QLearner> learner_;          // learning mode
  learn::LearningDriver* learning_driver_ = nullptr;  // owned by module_
  Clock::time_point last_q_;
  mutable nlohmann::json qtable_json_;  // built once (while learning: about once a second)
  console::Channels channels_;
  SessionMailbox mailbox_;
  console::EchoBox echo_;

  std::unique_ptr<Rng> rng_;
  RobotSpec spec_ = world_.robot;          // the robot the modules are for: the scene's or the ROS 2 profile's
  std::unique_ptr<ros2::Ros2Robot> ros2_;  // --robot ros2: the session's robot
  bool ros2_idle_ = false;
  std::unique_ptr<SimRobot> sim_;  // otherwise: the simulated robot, new on each restart
  Robot* robot_ = nullptr;
  std::unique_ptr<GoalModule> module_;
  NavigationModule* nav_ = nullptr;  // module_, when it is the navigation module
  std::unique_ptr<Runner> runner_;
  record::Frame frame_;                      // the last tick's
  bool executes_ = false, stepped_ = false;  // the tick running executes its decision / was a step
  struct NotedDecision {
    double time = 0;
    int rule = -1;
    std::string action;
    bool executed = false;
  };
  static constexpr size_t kMaxNotedDecisions = 64;
  std::vector<NotedDecision> decisions_;  // since the last display frame
  uint64_t decisions_dropped_ = 0;
  std::optional<NotedDecision> last_executed_;  // the last executed rule (not the wait rule)
  std::optional<NotedDecision> goal_setter_;    // the rule whose action set the interim goal
  std::string text_;
  Image camera_;
  cv::Mat edges_;
  double camera_time_ = 0;
  bool camera_pending_ = false;
  PathTrace path_;

  ModeMachine mode_;
  bool manual_drive_ = false;  // manual mode: drive commands, not an action's interim goal, drive
  bool step_ = false;          // paused: the next tick executes its decision
  double manual_v_ = 0, manual_omega_ = 0;
  bool unsaved_ = false, state_dirty_ = true;
  std::unique_ptr<RunRecorder> recorder_;
  std::string record_file_;
  std::optional<learn::DemoRecorder> demos_;  // demonstrations while recording
  uint64_t recorded_frames_ = 0;
  int recordings_ = 0;

  Clock::time_point wall_ref_, last_display_;
  double sim_ref_ = 0;
};

nlohmann::json LiveSession::QTableJson() const {
  if (!qtable_ && !learner_) return nullptr;
  if (qtable_json_.is_null()) {
    const learn::LearningDriver::Current now =
        learning_driver_ ? learning_driver_->Now() : learn::LearningDriver::Current{};
    qtable_json_ = QWindowJson(learner_ ? learner_->Table() : *qtable_,
                               learner_ ? options_.qtable : DriverTableName(options_), learner_.get(), now);
  }
  return qtable_json_;
}

}  // namespace

void RunLiveConsole(console::FoxgloveServer& server, const SceneArgs& scene, const WorldModel& world,
                    const RunOptions& options, const ConsoleSettings& settings, const std::function<bool()>& stop) {
  LiveSession session(server, scene, world, options, settings);
  const StopServer guard{server};  // before the session goes, even on an exception
  session.Run(stop);
}

}  // namespace mbl::app
