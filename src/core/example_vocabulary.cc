#include "core/example_vocabulary.h"

#include <cmath>

namespace mbl {
namespace {

constexpr double kNear = 0.3;  // m: an obstacle closer than this blocks the way
constexpr double kOpen = 1.0;  // m: a side further than this is an opening

MonitorRegistry<ExampleSituation> MakeExampleMonitors() {
  using S = ExampleSituation;
  using V = MonitorValues;
  MonitorRegistry<S> r;
  const auto scalar = [&r](const char* name, const char* unit, const char* description, double (*fn)(const S&)) {
    r.Add(MonitorInfo{name, MonitorKind::kScalar, description, unit, {}}, [fn](const S& s, const V&) { return fn(s); });
  };
  scalar("DIST_AHEAD", "m", "Free distance straight ahead", [](const S& s) { return s.front; });
  scalar("DIST_LEFT", "m", "Free distance to the left", [](const S& s) { return s.left; });
  scalar("DIST_RIGHT", "m", "Free distance to the right", [](const S& s) { return s.right; });
  scalar("GOAL_BEARING", "deg", "Bearing of the goal, anticlockwise from ahead (0 when not visible)",
         [](const S& s) { return s.goal_visible ? s.goal_bearing : 0.0; });
  scalar("BATTERY", "fraction", "Battery charge, 1 = full", [](const S& s) { return s.battery; });

  // Boolean monitors read the scalars above, which shows dependency ordering at work.
  const auto threshold = [&r](const char* name, const char* description, const char* reads, bool below, double limit) {
    r.Add(MonitorInfo{name, MonitorKind::kBool, description, "", {reads}},
          MonitorRegistry<S>::Factory([reads, below, limit](const MonitorSchema& schema) {
            struct Threshold : Monitor<S> {
              Threshold(MonitorRef ref, bool b, double l) : in(ref), below(b), limit(l) {}
              double Evaluate(const S&, const V& v) override {
                const double x = in.Scalar(v);
                return below ? x < limit : x > limit;
              }
              MonitorRef in;
              bool below;
              double limit;
            };
            return std::make_unique<Threshold>(MonitorRef(schema, reads), below, limit);
          }));
  };
  threshold("BLOCKED_AHEAD", "An obstacle is closer than 0.3 m ahead", "DIST_AHEAD", true, kNear);
  threshold("BLOCKED_LEFT", "An obstacle is closer than 0.3 m on the left", "DIST_LEFT", true, kNear);
  threshold("BLOCKED_RIGHT", "An obstacle is closer than 0.3 m on the right", "DIST_RIGHT", true, kNear);
  threshold("OPEN_LEFT", "The left side is open beyond 1 m", "DIST_LEFT", false, kOpen);
  threshold("OPEN_RIGHT", "The right side is open beyond 1 m", "DIST_RIGHT", false, kOpen);
  threshold("BATTERY_LOW", "Battery below 20 %", "BATTERY", true, 0.2);
  r.Add(MonitorInfo{"GOAL_VISIBLE", MonitorKind::kBool, "The goal is in view", "", {}},
        [](const S& s, const V&) { return s.goal_visible ? 1.0 : 0.0; });
  r.Add(MonitorInfo{"GOAL_AHEAD",
                    MonitorKind::kBool,
                    "The goal is within 10 deg of straight ahead",
                    "",
                    {"GOAL_VISIBLE", "GOAL_BEARING"}},
        [](const S& s, const V&) { return s.goal_visible && std::abs(s.goal_bearing) <= 10 ? 1.0 : 0.0; });
  r.Add(
      MonitorInfo{
          "GOAL_LEFT", MonitorKind::kBool, "The goal is visible more than 10 deg to the left", "", {"GOAL_VISIBLE"}},
      [](const S& s, const V&) { return s.goal_visible && s.goal_bearing > 10 ? 1.0 : 0.0; });
  r.Add(
      MonitorInfo{
          "GOAL_RIGHT", MonitorKind::kBool, "The goal is visible more than 10 deg to the right", "", {"GOAL_VISIBLE"}},
      [](const S& s, const V&) { return s.goal_visible && s.goal_bearing < -10 ? 1.0 : 0.0; });
  return r;
}

// The example's actions carry the navigation's names (tables/example.mbt reads like a navigation
// table) but no behaviour: the core only selects them. The real ones are registered in src/nav.
ActionSet MakeExampleActions() {
  ActionSet a;
  const auto add = [&a](const char* name, const char* description, bool motion = true) {
    a.Add({name, description, motion});
  };
  add("MG", "Head for the goal");
  add("RL180", "Turn round to the left");
  add("RL90", "Quarter turn left");
  add("RL", "Turn a little left");
  add("RR", "Turn a little right");
  add("RR90", "Quarter turn right");
  add("RR180", "Turn round to the right");
  add("SL", "Step ahead-left");
  add("SC", "Step ahead");
  add("SR", "Step ahead-right");
  add("MM", "Wander somewhere free");
  add("STOP", "Stop");
  add("-", "Continue", false);
  return a;
}

}  // namespace

const MonitorRegistry<ExampleSituation>& ExampleMonitors() {
  static const MonitorRegistry<ExampleSituation> registry = MakeExampleMonitors();
  return registry;
}

const ActionSet& ExampleActions() {
  static const ActionSet actions = MakeExampleActions();
  return actions;
}

Vocabulary ExampleVocabulary() { return {&ExampleMonitors().schema(), &ExampleActions()}; }

}  // namespace mbl
