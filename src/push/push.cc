#include "push/push.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <vector>

#include "push/sight.h"

namespace mbl::push {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What the module believes of the world, in the odometry frame (m, rad).
struct World {
  double time = 0;
  Pose2 pose;                                      // the robot (odometry)
  std::optional<Vec2> box;                         // the box's centre
  std::optional<Vec2> target;                      // the target's post
  double box_seen = -1e9;                          // s, when the box was last in view
  std::optional<Sighting> box_view;                // in the latest camera frame (robot frame)
  std::optional<Sighting> target_view;             // in the latest camera frame
  double front = kNaN, left = kNaN, right = kNaN;  // m, the PSDs (+infinity: nothing in range)
  bool stalled = false;                            // driving on, and the robot does not get on
  bool backed_off = false;                         // the last BACK_OFF has run its course
  bool looked_around = false;                      // SEARCH turned a full circle since WANDER last ran a while

  double Bearing(Vec2 p) const {
    const Vec2 d = p - pose.Position();
    return WrapAngle(std::atan2(d.y, d.x) - pose.theta);
  }
  // The angle at the box between the way from the robot to the box and the way from the box to
  // the target: 0 when the robot stands right behind the box.
  double PushAngle() const {
    if (!box || !target) return kNaN;
    const Vec2 in = *box - pose.Position(), out = *target - *box;
    return WrapAngle(std::atan2(out.y, out.x) - std::atan2(in.y, in.x));
  }
};

using Input = World;
constexpr double Deg(double rad) { return rad * 180 / kPi; }
double Mm(double m) { return 1000 * std::min(m, 2.0); }  // the PSDs' range: 2 m stands for nothing

const MonitorRegistry<Input>& Monitors() {
  static const MonitorRegistry<Input> registry = [] {
    MonitorRegistry<Input> r;
    using V = const MonitorValues&;
    const auto flag = [&](const char* name, const char* what, auto f) {
      r.Add({name, MonitorKind::kBool, what, "", {}}, [f](const Input& w, V) { return f(w) ? 1.0 : 0.0; });
    };
    const auto scalar = [&](const char* name, const char* unit, const char* what, auto f) {
      r.Add({name, MonitorKind::kScalar, what, unit, {}}, [f](const Input& w, V) { return f(w); });
    };
    flag("BOX_SEEN", "The box is in the latest camera frame", [](const World& w) { return w.box_view.has_value(); });
    flag("BOX_KNOWN", "Where the box is, is known (seen in the last 20 s)",
         [](const World& w) { return w.box && w.time - w.box_seen < 20; });
    flag("BOX_CLOSE", "The box fills the bottom of the image: against the robot's front, or nearly",
         [](const World& w) { return w.box_view && w.box_view->close; });
    scalar("BOX_VIEW_BEARING", "deg", "Bearing of the box in the latest frame (NaN: not in view)",
           [](const World& w) { return w.box_view ? Deg(w.box_view->bearing) : kNaN; });
    scalar("BOX_FACE", "deg", "The box's visible face against the line of sight (0: square on; NaN: not seen)",
           [](const World& w) { return w.box_view && !w.box_view->close ? Deg(w.box_view->face) : kNaN; });
    scalar("BOX_BEARING", "deg", "Bearing of the remembered box",
           [](const World& w) { return w.box ? Deg(w.Bearing(*w.box)) : kNaN; });
    scalar("BOX_DISTANCE", "mm", "Robot centre to the remembered box's centre",
           [](const World& w) { return w.box ? 1000 * Norm(*w.box - w.pose.Position()) : kNaN; });
    flag("TARGET_SEEN", "The target's post is in the latest camera frame",
         [](const World& w) { return w.target_view.has_value(); });
    flag("TARGET_KNOWN", "Where the target is, is known", [](const World& w) { return w.target.has_value(); });
    scalar("TARGET_BEARING", "deg", "Bearing of the remembered target",
           [](const World& w) { return w.target ? Deg(w.Bearing(*w.target)) : kNaN; });
    scalar("BOX_TARGET_DISTANCE", "mm", "The remembered box's centre to the target's post",
           [](const World& w) { return w.box && w.target ? 1000 * Norm(*w.target - *w.box) : kNaN; });
    scalar("BOX_TARGET_GAP", "mm", "The box's centre to the target's post, both in the latest frame (NaN: not both)",
           [](const World& w) {
             return w.box_view && w.target_view ? 1000 * Norm(w.target_view->at - w.box_view->at) : kNaN;
           });
    scalar("PUSH_ANGLE", "deg", "At the box, from the way robot-box to the way box-target (0: right behind it)",
           [](const World& w) { return Deg(w.PushAngle()); });
    scalar("PSD_FRONT", "mm", "Front PSD distance (2000: nothing in range)",
           [](const World& w) { return Mm(w.front); });
    scalar("PSD_LEFT", "mm", "Left PSD distance", [](const World& w) { return Mm(w.left); });
    scalar("PSD_RIGHT", "mm", "Right PSD distance", [](const World& w) { return Mm(w.right); });
    flag("STALLED", "Driving on, and the robot got less than a third of the way it drove for over the last second",
         [](const World& w) { return w.stalled; });
    flag("BACKED_OFF", "The last back-off has run its course", [](const World& w) { return w.backed_off; });
    flag("LOOKED_AROUND", "Turned a full circle on the spot since it last wandered on",
         [](const World& w) { return w.looked_around; });
    return r;
  }();
  return registry;
}

enum Action { kSearch, kWander, kGoBehind, kFaceBox, kPush, kBackOff, kAvoid, kDone, kContinue };
const ActionSet& Actions() {
  static const ActionSet actions = [] {
    ActionSet a;
    a.Add({"SEARCH", "turn on the spot, looking for the box and the target"});
    a.Add({"WANDER", "drive on, turning away from walls, to see more"});
    a.Add({"GO_BEHIND", "drive round the box to the point behind it, on the far side from the target"});
    a.Add({"FACE_BOX", "turn to face the box"});
    a.Add({"PUSH", "drive into the box, steering it towards the target and keeping it in front"});
    a.Add({"BACK_OFF", "reverse away from the box for a second, to come at it again"});
    a.Add({"AVOID", "turn away from the wall in front"});
    a.Add({"DONE", "the box is at the target: report success", false});
    a.Add({"-", "continue", false});
    return a;
  }();
  return actions;
}

// The PSD pointing nearest `angle` (rad): robots name their sensors in their own ways.
int PsdNear(const RobotSpec& robot, double angle) {
  int best = -1;
  for (int i = 0; i < static_cast<int>(robot.psds.size()); ++i) {
    const double d = std::abs(WrapAngle(robot.psds[i].angle - angle));
    if (best < 0 || d < std::abs(WrapAngle(robot.psds[best].angle - angle))) best = i;
  }
  return best;
}

class PushBox final : public GoalModule {
 public:
  /// `find_only`: succeed as soon as the box and the target have been seen (find_box).
  PushBox(const ModuleContext& c, bool find_only)
      : find_only_(find_only),
        name_(c.name),
        robot_(c.robot),
        rng_(c.rng),
        time_limit_(c.time_limit.value_or(600)),
        engine_(Monitors(), Actions(), c.table),
        front_(PsdNear(c.robot, 0)),
        left_(PsdNear(c.robot, kPi / 2)),
        right_(PsdNear(c.robot, -kPi / 2)) {
    if (!c.settings.empty()) throw InputError({c.settings, 0, 0}, "push_box takes no settings file");
    if (c.memory) {  // where the modules before it saw the box and the target
      if (const auto it = c.memory->places.find("box"); it != c.memory->places.end()) {
        w_.box = c.memory->ToOdometry(it->second);
      }
      if (const auto it = c.memory->places.find("target"); it != c.memory->places.end())
        w_.target = c.memory->ToOdometry(it->second);
    }
    if (!robot_.camera || front_ < 0) throw InputError({"--module", 0, 0}, "push_box needs a camera and a PSD");
  }

  const std::string& Name() const override { return name_; }
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return reason_; }
  std::string ReasonText() const override { return reason_text_; }
  void Abort() override { Fail(FailReason::kAborted, "aborted"); }
  int64_t Decisions() const override { return decisions_; }
  bool SetTable(const RuleTable& table) override {
    engine_.SetTable(table);
    return true;
  }
  void Describe(record::Frame& frame) const override {
    engine_.Describe(frame);
    frame.interim = {};
    if (action_ == kGoBehind || action_ == kPush) {
      frame.interim.kind = "point";
      frame.interim.point = waypoint_;
      frame.interim.action = Actions().info(action_).name;
      frame.interim.set_time = action_since_;
    }
  }

  void Remember(WorldMemory& memory) const override {
    if (w_.box) memory.places["box"] = memory.FromOdometry(*w_.box);
    if (w_.target) memory.places["target"] = memory.FromOdometry(*w_.target);
  }

  Command Tick(const SensorData& data) override {
    if (status_ != ModuleStatus::kRunning) return {};
    Sense(data);
    if (!start_) {  // times count from the module's first tick (in a plan, a later step's)
      start_ = data.time;
      last_push_ = action_since_ = data.time;
      if (w_.box) w_.box_seen = data.time;  // (remembered: as good as just seen)
    }
    const double elapsed = data.time - *start_;
    if (elapsed >= time_limit_) return Fail(FailReason::kTimedOut, "timed_out");
    if (find_only_ && w_.box && w_.target && data.time - w_.box_seen < 1) {
      status_ = ModuleStatus::kSucceeded;
      return {};
    }
    if (!w_.box && elapsed > kFindTime) return Fail(FailReason::kOther, "box_not_found");
    if (!w_.target && elapsed > kFindTime) return Fail(FailReason::kOther, "target_not_found");
    if (w_.box && data.time - w_.box_seen > 60) return Fail(FailReason::kOther, "box_lost");

    const int action = engine_.Decide(w_, data.time, rng_);
    if (action != kContinue && action >= 0) {
      ++decisions_;
      if (action != action_) {
        if (action == kBackOff && action_ == kPush) OnBackOff();
        // Stalled on the way: go round the box the other way, wander off another way.
        if (action == kBackOff && w_.stalled && action_ == kGoBehind) other_way_ = !other_way_;
        if (action == kBackOff && w_.stalled && action_ == kWander)
          wander_heading_ = WrapAngle(wander_heading_ + kPi / 2);
        action_ = action;
        action_since_ = data.time;
      }
    }
    if (action_ == kDone) {
      status_ = ModuleStatus::kSucceeded;
      return {};
    }
    // Jammed: pushes that got the box no nearer the target, or no way round it to push it.
    if (action_ == kPush || !w_.box || !w_.target) last_push_ = data.time;
    if (jams_ >= 4 || data.time - last_push_ > kNoWayRound) return Fail(FailReason::kOther, "box_jammed");
    const Command command = Drive(data.time);
    commanded_.push_back({data.time, command.v});
    return command;
  }

 private:
  void Sense(const SensorData& data) {
    w_.time = data.time;
    w_.pose = data.odometry;
    const auto psd = [&](int i) {
      return i >= 0 && i < static_cast<int>(data.psd.size()) ? data.psd[i].distance : kNaN;
    };
    w_.front = psd(front_);
    w_.left = psd(left_);
    w_.right = psd(right_);
    if (data.camera) {
      w_.box_view = SeeBox(*data.camera, robot_, kBoxSide);
      w_.target_view = SeeTarget(*data.camera, robot_, kPostHeight, kPostDiameter);
      // The frame was taken at the pose of its time; at 10 Hz and these speeds, the current one.
      if (w_.box_view) {
        const Vec2 at = w_.pose.ToWorld(w_.box_view->at);
        w_.box = w_.box && Norm(*w_.box - at) < 0.3 ? 0.5 * (*w_.box + at) : at;
        w_.box_seen = data.time;
      }
      if (w_.target_view) {
        const Vec2 at = w_.pose.ToWorld(w_.target_view->at);
        // Far off, the post's top is a pixel or two: later, nearer views count for more.
        w_.target = w_.target && Norm(*w_.target - at) < 0.5 ? *w_.target + 0.3 * (at - *w_.target) : at;
      }
    }
    // Stalled: over the last second of pushing the robot got less than a third of the way it drove for.
    odometry_.push_back({data.time, w_.pose.Position()});
    while (!odometry_.empty() && odometry_.front().first < data.time - 1.0) odometry_.erase(odometry_.begin());
    while (!commanded_.empty() && commanded_.front().first < data.time - 1.0) commanded_.erase(commanded_.begin());
    double wanted = 0;  // m the commands asked for
    for (size_t k = 0; k < commanded_.size(); ++k) {
      const double next = k + 1 < commanded_.size() ? commanded_[k + 1].first : data.time;
      wanted += std::max(commanded_[k].second, 0.0) * (next - commanded_[k].first);
    }
    const double got = Norm(odometry_.back().second - odometry_.front().second);
    // (Walls lower than the PSDs' beams, which only the camera sees, stop the robot unseen.)
    // Pushing, a third of the way is a stall (the box jams); otherwise only standing still is.
    const double part = action_ == kPush ? 1.0 / 3 : action_ == kGoBehind || action_ == kWander ? 0.1 : 0.0;
    w_.stalled = data.time - action_since_ > 1.0 && wanted > 0.05 && got < wanted * part;
    w_.backed_off = action_ == kBackOff && data.time - action_since_ > kBackOffTime;
    // Looking round: a full turn of SEARCH; wandering on for a while makes it worth another.
    if (action_ == kSearch) {
      turned_ += std::abs(WrapAngle(w_.pose.theta - last_theta_));
      LookOut();
    }
    ++visits_[Cell(w_.pose.Position())];
    if (action_ == kWander && data.time - action_since_ > kWanderTime) turned_ = 0;
    last_theta_ = w_.pose.theta;
    w_.looked_around = turned_ >= 2 * kPi;
  }

  // Where to wander next: while turning round, the heading whose front PSD sees furthest into
  // the places visited least.
  static std::pair<int, int> Cell(Vec2 p) {
    return {static_cast<int>(std::floor(p.x / kCell)), static_cast<int>(std::floor(p.y / kCell))};
  }
  void LookOut() {
    const double reach = std::isnan(w_.front) ? 0.0 : std::min(w_.front, 2.0);
    const Vec2 end = w_.pose.ToWorld({std::max(reach - 0.3, 0.0), 0});
    const auto it = visits_.find(Cell(end));
    const double score = reach - 0.02 * (it == visits_.end() ? 0 : it->second);  // (50 ticks in a cell: -1 m)
    if (turned_ < 0.3 || score > wander_score_) {  // (a new turn forgets the last one's choice)
      wander_score_ = score;
      wander_heading_ = w_.pose.theta;
    }
  }

  // A back-off from a push: a jam when the box has not come nearer the target since the last one.
  void OnBackOff() {
    if (!w_.box || !w_.target) return;
    const double d = Norm(*w_.target - *w_.box);
    if (d > best_distance_ - 0.05)
      ++jams_;
    else
      jams_ = 0;
    best_distance_ = std::min(best_distance_, d);
  }

  // Towards `p` (odometry frame): turn on the spot when facing away, drive when facing it.
  Command DriveTo(Vec2 p, double speed) const {
    const double e = w_.Bearing(p);
    const double c = std::cos(e);
    return {c > 0 ? speed * c * c : 0.0, std::clamp(3 * e, -1.5, 1.5), {}};
  }

  Command Drive(double time) {
    switch (action_) {
      case kSearch: return {0, 1.2, {}};
      case kWander: {  // the chosen heading, turning away from walls
        const double left = std::isnan(w_.left) ? 2 : w_.left, right = std::isnan(w_.right) ? 2 : w_.right;
        if (w_.front < 0.25) return {0, left > right ? 1.5 : -1.5, {}};
        const double e = WrapAngle(wander_heading_ - w_.pose.theta);
        if (std::abs(e) > 0.5) return {0, std::copysign(1.5, e), {}};
        const double walls = std::min(left, 0.4) - std::min(right, 0.4);
        return {0.2, std::clamp(2 * e + 2 * walls, -1.0, 1.0), {}};
      }
      case kAvoid: {
        const double left = std::isnan(w_.left) ? 2 : w_.left, right = std::isnan(w_.right) ? 2 : w_.right;
        return {-0.05, left > right ? 1.5 : -1.5, {}};
      }
      case kBackOff: return time - action_since_ < kBackOffTime ? Command{-0.12, 0, {}} : Command{};
      case kFaceBox:
        if (!w_.box) return {};
        return {0, std::clamp(3 * w_.Bearing(*w_.box), -1.5, 1.5), {}};
      case kGoBehind: return GoBehind();
      case kPush: return Push();
      default: return {};
    }
  }

  // Round the box on a circle clear of it, to the point behind it on the line from the target.
  Command GoBehind() {
    if (!w_.box || !w_.target) return {};
    const Vec2 box = *w_.box, away = *w_.box - *w_.target;
    const double behind = std::atan2(away.y, away.x);
    const Vec2 from_box = w_.pose.Position() - box;
    const double at = std::atan2(from_box.y, from_box.x);
    const double off = WrapAngle(behind - at);
    constexpr double kBehind = 0.093 + kBoxSide / 2 + 0.12, kRound = 0.36;
    if (std::abs(off) > DegToRad(25)) {
      const double step = std::copysign(std::min(std::abs(off), DegToRad(60)), other_way_ ? -off : off);
      waypoint_ = box + Vec2{kRound * std::cos(at + step), kRound * std::sin(at + step)};
    } else {
      waypoint_ = box + Vec2{kBehind * std::cos(behind), kBehind * std::sin(behind)};
    }
    return DriveTo(waypoint_, 0.2);
  }

  // Into the box, steering it at the target: keep the box in the middle of the view (an off-centre
  // push turns it away) and head for the target.
  Command Push() {
    if (!w_.box_view) return w_.box ? DriveTo(*w_.box, 0.1) : Command{};
    const double keep = w_.box_view->bearing;
    const double aim = w_.target ? w_.Bearing(*w_.target) : 0.0;
    waypoint_ = w_.target.value_or(*w_.box);
    return {0.12, std::clamp(2.5 * keep + 0.8 * aim, -1.0, 1.0), {}};
  }

  Command Fail(FailReason reason, std::string text) {
    status_ = ModuleStatus::kFailed;
    reason_ = reason;
    reason_text_ = std::move(text);
    return {};
  }

  static constexpr double kFindTime = 400;  // s to find the box and the target
  bool find_only_;
  std::optional<double> start_;                // s, the first tick's time
  static constexpr double kBackOffTime = 1.5;  // s
  static constexpr double kWanderTime = 6;     // s of wandering between looks round
  static constexpr double kNoWayRound = 45;    // s of trying to get behind the box without a push
  std::string name_;
  const RobotSpec& robot_;
  Rng& rng_;
  double time_limit_;
  RuleEngine<Input> engine_;
  int front_, left_, right_;
  World w_;
  int action_ = kSearch;
  double action_since_ = 0;
  Vec2 waypoint_;
  std::vector<std::pair<double, Vec2>> odometry_;     // the last second's positions
  std::vector<std::pair<double, double>> commanded_;  // the last second's commanded speeds
  double turned_ = 0;                                 // rad turned while searching
  static constexpr double kCell = 0.5;                // m, of the visit counts
  std::map<std::pair<int, int>, int> visits_;         // ticks spent per cell (odometry frame)
  double wander_score_ = 0, wander_heading_ = 0;
  double last_theta_ = 0;
  bool other_way_ = false;  // round the box the long way (the short one was blocked)
  double last_push_ = 0;    // s: the last tick pushing (or not knowing where to push)
  int jams_ = 0;
  double best_distance_ = std::numeric_limits<double>::infinity();
  int64_t decisions_ = 0;
  ModuleStatus status_ = ModuleStatus::kRunning;
  FailReason reason_ = FailReason::kNone;
  std::string reason_text_;
};

}  // namespace

void Register(Registry& registry) {
  registry.AddVocabulary({"push",
                          "A2: the box and the target as seen and remembered, the PSDs, pushing progress",
                          {&Monitors().schema(), &Actions()}});
  registry.AddModule({"push_box", "push the blue box into the target zone that the green post marks", "push",
                      "builtin:tables/push.mbt",
                      [](const ModuleContext& c) { return std::make_unique<PushBox>(c, false); },
                      SuccessTruth::kBoxAtTarget});
  registry.AddModule({"find_box", "look for the blue box and the green target post until both are seen", "push",
                      "builtin:tables/push.mbt",
                      [](const ModuleContext& c) { return std::make_unique<PushBox>(c, true); }});
}

}  // namespace mbl::push
