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
    r.Add(MonitorInfo{name, MonitorKind::kScalar, description, unit, {}},
          [fn](const S& s, const V&) { return fn(s); });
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
  r.Add(MonitorInfo{"GOAL_AHEAD", MonitorKind::kBool, "The goal is within 10 deg of straight ahead", "",
                    {"GOAL_VISIBLE", "GOAL_BEARING"}},
        [](const S& s, const V&) { return s.goal_visible && std::abs(s.goal_bearing) <= 10 ? 1.0 : 0.0; });
  r.Add(MonitorInfo{"GOAL_LEFT", MonitorKind::kBool, "The goal is visible more than 10 deg to the left", "",
                    {"GOAL_VISIBLE"}},
        [](const S& s, const V&) { return s.goal_visible && s.goal_bearing > 10 ? 1.0 : 0.0; });
  r.Add(MonitorInfo{"GOAL_RIGHT", MonitorKind::kBool, "The goal is visible more than 10 deg to the right", "",
                    {"GOAL_VISIBLE"}},
        [](const S& s, const V&) { return s.goal_visible && s.goal_bearing < -10 ? 1.0 : 0.0; });
  return r;
}

ActionSet MakeDissertationActions() {
  ActionSet a;
  const auto add = [&a](const char* name, const char* description, bool motion = true) {
    a.Add({name, description, motion});
  };
  add("MG", "Move towards the end goal");
  add("CL", "Turn the camera to the left", false);
  add("CC", "Turn the camera directly forward", false);
  add("CR", "Turn the camera to the right", false);
  add("RL180", "Turn around, anticlockwise");
  add("RL90", "Turn 90 degrees to the left");
  add("RLL", "Large rotation to the left");
  add("RL", "Small rotation to the left");
  add("RR", "Small rotation to the right");
  add("RRR", "Large rotation to the right");
  add("RR90", "Turn 90 degrees to the right");
  add("RR180", "Turn around, clockwise");
  add("FL", "Rotate to face the area of interest on the left");
  add("MC", "Move to the centremost area of interest");
  add("FR", "Rotate to face the area of interest on the right");
  add("SL", "A small step forward and to the left");
  add("SC", "A small step directly forward");
  add("SR", "A small step forward and to the right");
  add("MM", "Pick a random accessible location");
  add("MX", "Move along the remembered map towards the nearest unexplored place");
  add("STOP", "Stop motion and other actions");
  add("SUSPEND", "Suspend motion", false);
  add("LEARN", "Select a random learning goal; set the highest learning rate");
  add("-", "Continue", false);
  return a;
}

}  // namespace

const MonitorRegistry<ExampleSituation>& ExampleMonitors() {
  static const MonitorRegistry<ExampleSituation> registry = MakeExampleMonitors();
  return registry;
}

const ActionSet& DissertationActions() {
  static const ActionSet actions = MakeDissertationActions();
  return actions;
}

Vocabulary ExampleVocabulary() { return {&ExampleMonitors().schema(), &DissertationActions()}; }

}  // namespace mbl
