#include "learn/qlearner.h"

#include <algorithm>
#include <cmath>

#include "learn/kinematics.h"

namespace mbl::learn {
namespace {

constexpr int kEvalMaxSteps = 100;

int Draw(Rng& rng, int n) { return std::min(n - 1, static_cast<int>(rng.Uniform01() * n)); }

}  // namespace

std::vector<Vec2> TestGoals(const StateGrid& states) {
  std::vector<Vec2> goals;
  goals.reserve(static_cast<size_t>(states.Count()));
  for (int s = 0; s < states.Count(); ++s) goals.push_back(states.Centre(s));
  return goals;
}

Evaluation EvaluatePolicy(const ProblemDef& def, const std::function<int(int)>& policy,
                          const std::vector<double>& grid_values, const std::vector<double>& optimal) {
  const StateGrid states(def.states);
  const ActionGrid actions(def.actions);
  const std::vector<Vec2> goals = TestGoals(states);
  Evaluation e;
  double time = 0, reference = 0, best = 0, rotation = 0;
  int failures = 0, reached = 0;
  for (size_t i = 0; i < goals.size(); ++i) {
    Vec2 goal = goals[i];
    const int start = states.StateOf(goal);
    double t = 0, turned = 0;
    bool ok = false;
    for (int step = 0; step < kEvalMaxSteps; ++step) {
      const int s = states.StateOf(goal);
      if (s == StateGrid::kOutside) break;
      const Action a = actions.Get(policy(s));
      const StepResult r = Step(states, def.actions, goal, a);
      t += r.time;
      turned += std::abs(a.omega) * r.time;
      if (r.outcome == Outcome::kReached) {
        ok = true;
        break;
      }
      if (r.outcome == Outcome::kLeft) break;
      goal = r.goal;
    }
    if (!ok) {
      ++failures;
      continue;
    }
    ++reached;
    time += t;
    rotation += turned;
    reference += grid_values[start];
    best += optimal.empty() ? 0.0 : optimal[i];
  }
  e.failure_rate = goals.empty() ? 0.0 : static_cast<double>(failures) / static_cast<double>(goals.size());
  e.time_ratio = reference > 0 ? time / reference : 0.0;
  e.mean_time = reached ? time / reached : 0.0;
  e.mean_optimal = reached ? best / reached : 0.0;
  e.mean_rotation = reached ? rotation / reached : 0.0;
  return e;
}

QLearner::QLearner(const ProblemDef& def, const LearnParams& params, uint64_t seed)
    : def_(def),
      params_(params),
      states_(def.states),
      actions_(def.actions),
      table_(def),
      visits_(static_cast<size_t>(table_.States()) * table_.Actions(), 0),
      rng_(seed) {
  table_.seed = seed;
  if (params_.dyna > 0) model_.resize(visits_.size(), Transition{0, 0, -2, 0, false});
}

double QLearner::Epsilon() const {
  return std::max(params_.epsilon_min,
                  params_.epsilon_start / (1.0 + static_cast<double>(steps_) / params_.epsilon_steps));
}

Transition QLearner::ToTransition(int s, int a, const StepResult& r) const {
  Transition t;
  t.s = s;
  t.a = a;
  t.next = r.next;
  t.cost = static_cast<float>(r.time + (r.outcome == Outcome::kLeft ? def_.leave_penalty : 0.0));
  t.done = r.outcome != Outcome::kContinue;
  return t;
}

void QLearner::Update(const Transition& t) {
  uint32_t& n = visits_[static_cast<size_t>(t.s) * table_.Actions() + t.a];
  if (n < UINT32_MAX) ++n;
  const double alpha = std::max(params_.alpha_min, 1.0 / n);
  const double target = -static_cast<double>(t.cost) + (t.done ? 0.0 : table_.Value(t.next));
  double& q = table_.Q(t.s, t.a);
  q += alpha * (target - q);
}

int QLearner::AddDemonstrations(const std::vector<DemoStep>& demos) {
  std::vector<Transition> added, hindsight;
  for (const DemoStep& d : demos) {
    const int s = states_.StateOf(d.goal);
    if (s < 0 || s >= states_.Count()) continue;
    StepResult r;
    r.outcome = d.outcome;
    r.time = d.time;
    r.next = d.outcome == Outcome::kReached ? states_.Terminal() : states_.StateOf(d.next);
    if (r.next == StateGrid::kOutside) r.outcome = Outcome::kLeft;
    if (r.next == states_.Terminal()) r.outcome = Outcome::kReached;
    const int a = actions_.Nearest(d.action.v, d.action.omega);
    added.push_back(ToTransition(s, a, r));
    // Hindsight: a demonstrated step that held its command for the whole duration is relabelled
    // as the grid action's arc (exact for the scripted demonstrator; for the console's, which
    // drove with acceleration limits, as close as the nearest grid action already is).
    if (params_.relabel > 0 && d.outcome != Outcome::kReached && std::abs(d.time - def_.actions.duration) <= 1e-6) {
      Relabel(a, IntegrateArc(actions_.Get(a), def_.actions.duration), hindsight);
    }
  }
  const int demonstrated = static_cast<int>(added.size());
  added.insert(added.end(), hindsight.begin(), hindsight.end());
  // Backward sweeps: values flow from the arrivals back along each demonstrated path at once.
  for (int pass = 0; pass < params_.demo_passes; ++pass) {
    for (auto it = added.rbegin(); it != added.rend(); ++it) Update(*it);
  }
  demos_.insert(demos_.end(), added.begin(), added.end());
  return demonstrated;
}

void QLearner::Relabel(int a, const Pose2& motion, std::vector<Transition>& into) {
  const Action action = actions_.Get(a);
  for (int k = 0; k < params_.relabel; ++k) {
    const int c = Draw(rng_, states_.Count());
    const Vec2 goal = states_.PointIn(c, rng_.Uniform01(), rng_.Uniform01());
    const Transition t = ToTransition(c, a, SameMotion(states_, def_.actions, goal, action, motion));
    Update(t);
    into.push_back(t);
  }
}

void QLearner::Remember(const Transition& t) {
  if (replay_.size() < static_cast<size_t>(params_.replay_capacity)) {
    replay_.push_back(t);
  } else {
    replay_[replay_head_] = t;
    replay_head_ = (replay_head_ + 1) % replay_.size();
  }
}

void QLearner::StartEpisode() {
  int rings = def_.states.rings;
  if (params_.progressive) {
    const double f = std::min(1.0, static_cast<double>(steps_ + 1) / static_cast<double>(params_.progressive_steps));
    rings = std::clamp(static_cast<int>(std::ceil(f * rings)), 1, rings);
  }
  const int s = Draw(rng_, rings * def_.states.sectors);
  goal_ = states_.PointIn(s, rng_.Uniform01(), rng_.Uniform01());
  BeginEpisode();
}

int QLearner::Select(int s) {
  const int na = actions_.Count();
  const size_t row = static_cast<size_t>(s) * na;
  const bool untried =
      std::all_of(visits_.begin() + static_cast<std::ptrdiff_t>(row),
                  visits_.begin() + static_cast<std::ptrdiff_t>(row + na), [](uint32_t n) { return n == 0; });
  if (untried || rng_.Uniform01() < Epsilon()) {
    if (params_.intensive && !untried) {
      const double u = rng_.Uniform01() * 3;
      if (u < 1) {  // next to the current best: lets the best drift towards the optimum
        const std::vector<int> near = actions_.Neighbours(table_.Best(s));
        if (!near.empty()) return near[static_cast<size_t>(Draw(rng_, static_cast<int>(near.size())))];
      } else if (u < 2) {  // the best neighbouring state's best action
        int best_state = -1;
        for (int n : states_.Neighbours(s)) {
          if (best_state < 0 || table_.Value(n) > table_.Value(best_state)) best_state = n;
        }
        if (best_state >= 0) return table_.Best(best_state);
      }
    }
    return Draw(rng_, na);
  }
  return table_.Best(s);
}

void QLearner::Train(int64_t steps, int64_t every, const std::function<void(const QLearner&)>& on_progress) {
  while (steps_ < steps && sim_seconds_ < sim_limit_) {
    if (!active_) StartEpisode();
    const int s = states_.StateOf(goal_);
    const int a = Select(s);
    const StepResult r = Step(states_, def_.actions, goal_, actions_.Get(a));
    goal_ = r.goal;
    Experience(s, a, r);
    if (every > 0 && on_progress && steps_ % every == 0) on_progress(*this);
  }
}

void QLearner::BeginEpisode() {
  episode_steps_ = 0;
  episode_.clear();
  active_ = true;
  ++episodes_;
}

bool QLearner::Experience(int s, int a, const StepResult& r) {
  const int na = actions_.Count();
  const Transition t = ToTransition(s, a, r);
  Update(t);
  ++steps_;
  sim_seconds_ += r.time;
  if (params_.replay > 0 && params_.replay_backwards) episode_.push_back(t);
  bool ended = false;
  if (t.done || ++episode_steps_ >= params_.max_episode_steps) {
    active_ = false;
    ended = true;
    // Values flow from the arrival back along the whole path at once.
    for (auto it = episode_.rbegin(); it != episode_.rend(); ++it) Update(*it);
    episode_.clear();
  }

  if (params_.relabel > 0 && r.motion) {
    hindsight_.clear();
    Relabel(a, *r.motion, hindsight_);
    if (params_.replay > 0) {
      for (const Transition& h : hindsight_) Remember(h);
    }
  }
  if (params_.replay > 0 || !demos_.empty()) {
    if (params_.replay > 0) Remember(t);
    for (int i = 0; i < params_.replay; ++i) {
      const bool demo = !demos_.empty() && rng_.Uniform01() < params_.demo_fraction;
      const std::vector<Transition>& from = demo ? demos_ : replay_;
      Update(from[static_cast<size_t>(Draw(rng_, static_cast<int>(from.size())))]);
    }
  }
  if (params_.dyna > 0) {
    const size_t key = static_cast<size_t>(s) * na + a;
    if (model_[key].next == -2) observed_.push_back(static_cast<int32_t>(key));
    model_[key] = t;
    for (int i = 0; i < params_.dyna; ++i) {
      Update(
          model_[static_cast<size_t>(observed_[static_cast<size_t>(Draw(rng_, static_cast<int>(observed_.size())))])]);
    }
  }
  table_.trained_steps = steps_;
  table_.sim_hours = sim_seconds_ / 3600;
  return ended;
}

}  // namespace mbl::learn
