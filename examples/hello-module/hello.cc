// hello-module: a goal-module of one's own, built only against the installed SDK
// (docs/extending.md). The robot visits coloured posts in order (red, green, blue; then, in a plan,
// back to red): a C++ monitor with memory (where the next post is in the camera image), the
// actions that drive, the table-defined monitors of posts.mbt, and goal-modules that report
// success or failure to the planner.
#include <mbl/mbl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace hello {

enum Post { kRed, kGreen, kBlue };  // also the colour channel that dominates the post's pixels
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// What the monitors read each tick.
struct Sight {
  const mbl::SensorData& data;
  const mbl::RobotSpec& robot;
  Post next;  // the post to visit next
};

// NEXT_BEARING: the next post's bearing in degrees anticlockwise from ahead, NaN when it is not in
// view. Frames come at 10 Hz and ticks at 50: between frames it keeps the last frame's answer.
class NextBearing final : public mbl::Monitor<Sight> {
 public:
  double Evaluate(const Sight& s, const mbl::MonitorValues&) override {
    if (!s.data.camera && s.next == post_) return bearing_;
    post_ = s.next;
    bearing_ = kUnknown;
    if (!s.data.camera) return bearing_;
    const mbl::Image& im = s.data.camera->image;
    const int channel = s.next;
    double columns = 0;
    int count = 0;
    for (int i = 0; i < im.width * im.height; ++i) {
      const uint8_t* p = &im.rgb[3 * static_cast<size_t>(i)];
      const int sum = p[0] + p[1] + p[2];
      if (sum > 60 && 2 * p[channel] > sum) {  // (shade and light change brightness, not hue)
        columns += i % im.width;
        ++count;
      }
    }
    if (count < 6) return bearing_;
    const double f = im.width / 2.0 / std::tan(s.robot.camera->hfov / 2);  // (a frame came: there is a camera)
    bearing_ = mbl::RadToDeg(std::atan(((im.width - 1) / 2.0 - columns / count) / f) + s.data.camera->pan);
    return bearing_;
  }
  void Reset() override { post_ = -1; }

 private:
  int post_ = -1;  // the post bearing_ is of
  double bearing_ = kUnknown;
};

const mbl::MonitorRegistry<Sight>& Monitors() {
  static const mbl::MonitorRegistry<Sight> registry = [] {
    mbl::MonitorRegistry<Sight> r;
    r.Add({"NEXT_BEARING", mbl::MonitorKind::kScalar, "Bearing of the next post (NaN: not in view)", "deg", {}},
          [](const mbl::MonitorSchema&) { return std::make_unique<NextBearing>(); });
    r.Add({"PSD_FRONT", mbl::MonitorKind::kScalar, "Front PSD distance", "mm", {}},
          [](const Sight& s, const mbl::MonitorValues&) { return 1000 * std::min(s.data.psd.at(0).distance, 2.0); });
    return r;
  }();
  return registry;
}

enum Action { kSearch, kFace, kGo, kAvoid, kTouch, kContinue };
const mbl::ActionSet& Actions() {
  static const mbl::ActionSet actions = [] {
    mbl::ActionSet a;
    a.Add({"SEARCH", "turn on the spot to look for the next post"});
    a.Add({"FACE", "turn towards the next post"});
    a.Add({"GO", "drive at the next post"});
    a.Add({"AVOID", "back off turning: something else is in the way"});
    a.Add({"TOUCH", "count the post in front as visited", false});
    a.Add({"-", "continue", false});
    return a;
  }();
  return actions;
}

class VisitPosts final : public mbl::GoalModule {
 public:
  VisitPosts(const mbl::ModuleContext& c, std::vector<Post> order)
      : order_(std::move(order)),
        name_(c.name),
        robot_(c.robot),
        rng_(c.rng),
        time_limit_(c.time_limit.value_or(300)),
        engine_(Monitors(), Actions(), c.table),
        bearing_(engine_.Schema(), "NEXT_BEARING") {}

  const std::string& Name() const override { return name_; }
  mbl::ModuleStatus Status() const override { return status_; }
  mbl::FailReason Reason() const override { return reason_; }
  std::string ReasonText() const override { return reason_text_; }
  void Abort() override { Fail(mbl::FailReason::kAborted, "aborted"); }
  void Describe(mbl::record::Frame& frame) const override { engine_.Describe(frame); }
  int64_t Decisions() const override { return decisions_; }
  bool SetTable(const mbl::RuleTable& table) override {  // the console's rule edits
    engine_.SetTable(table);
    return true;
  }

  mbl::Command Tick(const mbl::SensorData& data) override {
    if (status_ != mbl::ModuleStatus::kRunning) return {};
    if (data.time >= time_limit_) return Fail(mbl::FailReason::kTimedOut, "timed_out");
    const int action = engine_.Decide(Sight{data, robot_, order_[visited_]}, data.time, rng_);
    if (action != kContinue) {
      action_ = action;
      ++decisions_;
    }
    const double bearing = mbl::DegToRad(engine_.Scalar(bearing_));
    if (!std::isnan(bearing)) last_seen_ = data.time;
    if (data.time - last_seen_ > kGiveUp) return Fail(mbl::FailReason::kOther, "post_not_found");  // its own reason
    mbl::Command command;
    switch (action_) {
      case kSearch: command.omega = 1.5; break;
      case kFace: command.omega = std::clamp(4 * bearing, -1.5, 1.5); break;
      case kGo: command = {0.25, std::clamp(3 * bearing, -1.0, 1.0), {}}; break;
      case kAvoid: command = {-0.1, 1.5, {}}; break;
      case kTouch:
        last_seen_ = data.time;
        if (++visited_ == order_.size()) status_ = mbl::ModuleStatus::kSucceeded;
        action_ = kSearch;
        break;
    }
    return status_ == mbl::ModuleStatus::kRunning ? command : mbl::Command{};
  }

 private:
  mbl::Command Fail(mbl::FailReason reason, std::string text) {
    status_ = mbl::ModuleStatus::kFailed;
    reason_ = reason;
    reason_text_ = std::move(text);
    return {};
  }

  std::vector<Post> order_;
  std::string name_;
  const mbl::RobotSpec& robot_;
  mbl::Rng& rng_;
  double time_limit_;
  mbl::RuleEngine<Sight> engine_;
  mbl::MonitorRef bearing_;
  size_t visited_ = 0;
  static constexpr double kGiveUp = 30;  // s without seeing the next post
  double last_seen_ = 0;
  int action_ = kSearch;
  int64_t decisions_ = 0;
  mbl::ModuleStatus status_ = mbl::ModuleStatus::kRunning;
  mbl::FailReason reason_ = mbl::FailReason::kNone;
  std::string reason_text_;
};

void Register(mbl::Registry& registry) {
  registry.AddVocabulary(
      {"posts", "hello-module: the next post's bearing, the front PSD", {&Monitors().schema(), &Actions()}});
  registry.AddModule({"visit_posts", "visit the red, the green and the blue post, in that order", "posts", "",
                      [](const mbl::ModuleContext& c) {
                        return std::make_unique<VisitPosts>(c, std::vector{kRed, kGreen, kBlue});
                      }});
  registry.AddModule({"return_to_red", "go back to the red post", "posts", "",
                      [](const mbl::ModuleContext& c) { return std::make_unique<VisitPosts>(c, std::vector{kRed}); }});
}

}  // namespace hello

int main(int argc, char** argv) {
  mbl::Registry registry = mbl::Builtins();
  hello::Register(registry);
  return mbl::Main(argc, argv, registry);
}
