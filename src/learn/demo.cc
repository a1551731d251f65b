#include "learn/demo.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "core/error.h"
#include "robot/text_scan.h"

namespace mbl::learn {

int DemonstratorAction(const ActionGrid& actions, Vec2 goal, const Demonstrator& demonstrator) {
  const ActionGridDef& d = actions.Def();
  const double bearing = std::atan2(goal.y, goal.x), distance = Norm(goal);
  const double omega = std::clamp(demonstrator.gain * bearing, -d.max_turn, d.max_turn);
  const double facing = std::max(0.0, std::cos(bearing));
  const double v =
      d.max_speed * std::pow(facing, demonstrator.facing_power) * std::min(1.0, distance / demonstrator.slow_distance);
  return actions.Nearest(v, omega);
}

std::vector<DemoStep> RecordDemonstrations(const ProblemDef& def, double seconds, Rng& rng,
                                           const Demonstrator& demonstrator) {
  const StateGrid states(def.states);
  const ActionGrid actions(def.actions);
  constexpr int kMaxSteps = 60;  // per goal
  std::vector<DemoStep> out;
  double time = 0;
  while (time < seconds) {
    const int s = std::min(states.Count() - 1, static_cast<int>(rng.Uniform01() * states.Count()));
    Vec2 goal = states.PointIn(s, rng.Uniform01(), rng.Uniform01());
    for (int i = 0; i < kMaxSteps && time < seconds; ++i) {
      const Action a = actions.Get(DemonstratorAction(actions, goal, demonstrator));
      const StepResult r = Step(states, def.actions, goal, a);
      DemoStep step{goal, a, r.time, r.goal, r.outcome, false};
      time += r.time;
      if (r.outcome == Outcome::kReached) step.next = {0, 0};
      step.end = r.outcome == Outcome::kContinue && (i + 1 == kMaxSteps || time >= seconds);
      out.push_back(step);
      if (r.outcome != Outcome::kContinue) break;
      goal = r.goal;
    }
  }
  return out;
}

std::string FormatDemos(const std::vector<DemoStep>& steps) {
  std::string out =
      "mbl-demos 1\n"
      "# goal_x goal_y (m, robot frame) v (m/s) omega (rad/s) time (s) next_x next_y (m) outcome\n";
  for (const DemoStep& s : steps) {
    const char* outcome = s.outcome == Outcome::kReached ? "reached"
                          : s.outcome == Outcome::kLeft  ? "left"
                          : s.end                        ? "end"
                                                         : "go";
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f %.6f %.6f %.6f %.6f %s\n", s.goal.x, s.goal.y, s.action.v,
                  s.action.omega, s.time, s.next.x, s.next.y, outcome);
    out += buf;
  }
  return out;
}

std::vector<DemoStep> ParseDemos(std::string_view text, const std::string& file) {
  std::vector<DemoStep> out;
  bool magic = false;
  for (const TextLine& line : SplitLines(text)) {
    const std::vector<Token> t = SplitTokens(line.text, "#");
    if (t.empty()) continue;
    if (!magic) {
      if (t[0].text != "mbl-demos")
        throw InputError({file, line.number, t[0].column}, "expected 'mbl-demos 1' (not a demonstration file?)");
      if (t.size() != 2 || t[1].text != "1") {
        throw InputError({file, line.number, t.size() > 1 ? t[1].column : t[0].column},
                         "expected version 1 after 'mbl-demos'");
      }
      magic = true;
      continue;
    }
    if (t.size() != 8) {
      const int column = t.size() > 8 ? t[8].column : static_cast<int>(line.text.size()) + 1;
      throw InputError({file, line.number, column},
                       "expected 8 fields 'GX GY V OMEGA T NX NY OUTCOME', got " + std::to_string(t.size()));
    }
    DemoStep s;
    s.goal = {ParseNumber(file, line.number, t[0], "GX (m)"), ParseNumber(file, line.number, t[1], "GY (m)")};
    s.action = {ParseNumber(file, line.number, t[2], "V (m/s)"), ParseNumber(file, line.number, t[3], "OMEGA (rad/s)")};
    s.time = ParseNumber(file, line.number, t[4], "T (s)");
    if (s.time < 0 || s.time > 1e4)
      throw InputError({file, line.number, t[4].column}, "expected a time T in [0, 10000] s");
    s.next = {ParseNumber(file, line.number, t[5], "NX (m)"), ParseNumber(file, line.number, t[6], "NY (m)")};
    const std::string_view o = t[7].text;
    if (o == "go") {
      s.outcome = Outcome::kContinue;
    } else if (o == "end") {
      s.outcome = Outcome::kContinue;
      s.end = true;
    } else if (o == "reached") {
      s.outcome = Outcome::kReached;
    } else if (o == "left") {
      s.outcome = Outcome::kLeft;
    } else {
      throw InputError({file, line.number, t[7].column},
                       "expected OUTCOME go, reached, left or end, got '" + std::string(o) + "'");
    }
    out.push_back(s);
  }
  if (!magic) throw InputError({file, 1, 1}, "expected 'mbl-demos 1' (empty file)");
  return out;
}

std::vector<DemoStep> LoadDemos(const std::string& path) { return ParseDemos(ReadTextFile(path, {path, 0, 0}), path); }

void SaveDemos(const std::vector<DemoStep>& steps, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out << FormatDemos(steps);
  if (!out) throw InputError({path, 0, 0}, "cannot write the demonstrations");
}

void DemoRecorder::Observe(double time, std::optional<Vec2> goal, Action command) {
  const bool driving = goal.has_value();
  if (open_) {
    const double held = time - open_->start;
    const bool changed = !driving || command.v != open_->action.v || command.omega != open_->action.omega;
    if (changed || held >= def_.actions.duration - 1e-9) {
      DemoStep step;
      step.goal = open_->goal;
      step.action = open_->action;
      step.time = held;
      step.next = driving ? *goal : open_->goal;
      if (driving && Norm(*goal) <= def_.states.reach) {
        step.outcome = Outcome::kReached;
      } else if (driving && grid_.StateOf(*goal) == StateGrid::kOutside) {
        step.outcome = Outcome::kLeft;
      }
      step.end = !driving;
      if (held > 0) steps_.push_back(step);
      open_.reset();
    }
  }
  if (driving && !open_) open_ = Open{*goal, command, time};
}

}  // namespace mbl::learn
