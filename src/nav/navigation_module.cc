#include "nav/navigation_module.h"

#include <cmath>
#include <cstdio>
#include <ostream>

#include "nav/nav_actions.h"

namespace mbl {

Vocabulary NavigationVocabulary() { return {&NavigationMonitors().schema(), &NavigationActions()}; }

NavigationModule::NavigationModule(std::string name, const RobotSpec& robot, const RuleTable& table,
                                   const NavConfig& config, NavGoal goal, Rng& rng, std::unique_ptr<Driver> driver,
                                   const WorldMemory* memory)
    : name_(std::move(name)),
      config_(config),
      goal_(goal),
      rng_(rng),
      perception_(robot),
      engine_(NavigationMonitors(), NavigationActions(), table),
      driver_(driver ? std::move(driver) : std::make_unique<CautiousDriver>(config)),
      progress_(config) {
  if (goal_.kind == NavGoal::Kind::kPoint) state_.explore.SetTarget(goal_.point);  // MX heads there when it can
  if (memory) {
    state_.explore.Import(memory->grid);
    localizer_.SetCorrection(memory->correction);
  }
}

void NavigationModule::Remember(WorldMemory& memory) const {
  memory.grid = state_.explore.Export();
  memory.correction = localizer_.Correction();
}

void NavigationModule::Abort() {
  if (status_ != ModuleStatus::kRunning) return;
  status_ = ModuleStatus::kFailed;
  reason_ = FailReason::kAborted;
}

void UpdateEndGoal(NavState& s, const Perception& perception, const NavGoal& goal, const NavConfig& config,
                   bool new_frame) {
  if (goal.kind == NavGoal::Kind::kPoint) {
    const Vec2 to = goal.point - s.odometry.Position();
    s.goal_seen_time = s.time;
    s.goal_seen_bearing = std::atan2(to.y, to.x);
    s.goal_seen_distance = Norm(to);
    s.end_goal_reached = Norm(to) <= goal.reach;
    return;
  }
  const GoalObservation& seen = perception.Goal();
  const bool fresh = seen.visible && s.time - seen.time <= 0.5;
  if (fresh && new_frame) {
    s.goal_seen_time = seen.time;
    s.goal_seen_bearing = WrapAngle(s.odometry.theta + seen.bearing);
    s.goal_seen_distance = seen.distance.value_or(0.0);
  }
  if (new_frame) {
    const bool close = fresh && ((seen.distance && *seen.distance <= config.goal_reached_distance) ||
                                 seen.width >= config.goal_reached_width);
    s.goal_close_frames = close ? s.goal_close_frames + 1 : 0;
  }
  // Two frames in a row: a single frame's estimate of the goal's base can be far too near, a
  // false success (docs/lab-notes.md).
  s.end_goal_reached = s.goal_close_frames >= 2;
}

void NavigationModule::UpdateState(const SensorData& data) {
  NavState& s = state_;
  const double dt = s.time > 0 ? data.time - s.time : 0.0;
  s.time = data.time;
  s.odometry = localizer_.Belief(data.odometry);
  s.headings.Add(data.time, s.odometry.theta);
  s.heading_change = s.headings.Change(data.time, config_.heading_window);
  s.positions.Add(data.time, s.odometry.Position());
  s.visits.Add(s.odometry.Position(), dt);
  if (data.camera) {
    s.last_frame_time = data.camera->time;
    s.frame_latency = data.time - data.camera->time;
  }
  s.explore.Visit(s.odometry.Position());
  if (data.camera) s.explore.Update(s.odometry, data.camera_pan, perception_.Map());

  UpdateEndGoal(s, perception_, goal_, config_, data.camera.has_value());

  // The interim goal: reached, or cancelled when no longer accessible. Set only where the map
  // shows it accessible (radius plus 3 cm clearance, known floor), it is kept while its way is
  // clear by a smaller margin, so that boundary noise of a few millimetres at the edge of what
  // is accessible does not cancel it (docs/lab-notes.md).
  if (s.goal.kind == GoalKind::kHeading) {
    if (std::abs(WrapAngle(s.goal.heading - s.odometry.theta)) <= config_.heading_tolerance) EndMotionGoal(s);
  } else if (s.goal.kind == GoalKind::kPoint) {
    const Vec2 local = s.odometry.ToLocal(s.goal.point);
    const double radius = perception_.Map().Config().robot_radius_mm / 1000.0;
    if (Norm(local) <= config_.point_tolerance) {
      EndMotionGoal(s);
    } else if (s.goal.action != Id(NavAction::kLearn) &&
               !perception_.Map().WayClear(local, radius + config_.keep_clearance)) {
      // (A LEARN goal is the learner's to end: it lies on the learner's grid, which reaches
      // beyond what the camera has seen; the learning driver gives it up when it leaves the grid.)
      EndMotionGoal(s);
      s.cancelled = true;
    }
  }
  // Decisions are taken while not pursuing, and MX chains its points while nearing one; only
  // then is the way to a frontier needed.
  if (!s.Pursuing() || NearingMxGoal(s, config_)) s.explore.Plan(s.odometry.Position());
}

Command NavigationModule::Tick(const SensorData& data) {
  if (status_ != ModuleStatus::kRunning) return Command{};
  if (!started_) {
    started_ = true;
    state_.camera_target = data.camera_pan;
  }
  if (config_.correct_drift) localizer_.Predict(data.odometry);
  perception_.Update(data, localizer_.Belief(data.odometry));
  if (data.camera && config_.correct_drift) localizer_.Match(data.odometry, perception_.Map());
  UpdateState(data);

  const int action = engine_.Decide(NavContext{perception_, data, state_, config_}, state_.time, rng_);
  if (execute_ || execute_once_) {
    execute_once_ = false;
    action_effect_ = ExecuteAction(action, {state_, perception_, config_, rng_});
    state_.no_effect = !action_effect_;
    if (engine_.LastDecision().chosen >= 0 && action != Id(NavAction::kContinue)) ++decisions_;
  }

  if (state_.end_goal_reached) {
    status_ = ModuleStatus::kSucceeded;
    EndMotionGoal(state_);
    return Command{0, 0, state_.camera_target};
  }
  const DriveInput input{state_.time, state_.odometry, state_.goal, state_.Suspended(), &perception_.Map()};
  Command command = driver_->Drive(input, perception_.Spec());
  if (driver_->GaveUp()) {
    EndMotionGoal(state_);
    state_.cancelled = true;
  }
  if (manual_) {
    command.v = manual_->v;
    command.omega = manual_->omega;
    command.camera_pan = state_.camera_target;
    return command;
  }
  command.camera_pan = state_.camera_target;
  reason_ = progress_.Check(state_.time, state_.odometry, command);
  if (reason_ != FailReason::kNone) status_ = ModuleStatus::kFailed;
  return command;
}

void NavigationModule::Describe(record::Frame& f) const {
  const SpatialMap& map = perception_.Map();
  f.map.range_mm = map.RangeMm();
  for (int i = 0; i < kBins; ++i) f.map.source[i] = static_cast<uint8_t>(map.Sources()[i]);
  f.map.age_mm = map.AgeMm();
  f.map.accessible_mm = map.AccessibleMm();
  f.map.interest_mm = map.InterestMm();
  f.map.unknown = map.UnknownBins();
  f.interest = map.AnyInterest();
  f.goal = perception_.Goal();
  engine_.Describe(f);
  f.effect = action_effect_;
  const InterimGoal& g = state_.goal;
  f.interim.kind = GoalKindName(g.kind);
  f.interim.heading = g.heading;
  f.interim.point = g.point;
  f.interim.action = ActionName(g.action);
  f.interim.set_time = g.set_time;
  f.interim.speed = g.speed;
  const auto& vision = perception_.Camera();
  if (f.camera && vision && !vision->Edges().empty() && vision->Edges().isContinuous()) {
    const cv::Mat& edges = vision->Edges();
    f.edge_pixels = {edges.cols, edges.rows, 1, edges.data};
  }
}

bool NavigationModule::SetTable(const RuleTable& table) {
  engine_.SetTable(table);  // (the last decision's rule indices belonged to the old table)
  return true;
}

bool NavigationModule::PerformAction(int action) {
  action_effect_ = ExecuteAction(action, {state_, perception_, config_, rng_});
  state_.no_effect = !action_effect_;
  return action_effect_;
}

}  // namespace mbl
