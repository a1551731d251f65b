#include "learn/kinematics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace mbl::learn {
namespace {

TEST(Kinematics, ArcIsExact) {
  // A quarter circle of radius 0.5: v = 0.5, omega = 1 for pi/2 s.
  const Pose2 p = IntegrateArc({0.5, 1.0}, kPi / 2);
  EXPECT_NEAR(p.x, 0.5, 1e-12);
  EXPECT_NEAR(p.y, 0.5, 1e-12);
  EXPECT_NEAR(p.theta, kPi / 2, 1e-12);
  const Pose2 straight = IntegrateArc({0.6, 0.0}, 0.25);
  EXPECT_NEAR(straight.x, 0.15, 1e-12);
  EXPECT_EQ(straight.y, 0);
}

TEST(Kinematics, ReachTimeOnStraightAndArc) {
  EXPECT_NEAR(ReachTime({0.5, 0}, {0.5, 0}, 2.0, 0.1), 0.8, 1e-9);
  EXPECT_LT(ReachTime({0.5, 0.3}, {0.5, 0}, 2.0, 0.1), 0);
  // The arc of radius 0.5 passes through (0.5, 0.5) at t = pi/2.
  const double t = ReachTime({0.5, 0.5}, {0.5, 1.0}, 3.0, 1e-6);
  EXPECT_NEAR(t, kPi / 2, 1e-4);
}

TEST(Kinematics, ReachTimeAgreesWithTheSampledPath) {
  // Goals near and far, on and off the path, for turns on the spot, straight lines and arcs:
  // reached exactly when some point of the densely sampled path is within reach.
  const double reach = 0.06, t_end = 0.25;
  int reached = 0, missed = 0;
  for (const Action a : {Action{0, 3}, Action{0.6, 0}, Action{0.3, 2.6}, Action{0.5, -5}, Action{0.1, 5.2}}) {
    for (double x = -0.3; x <= 0.3; x += 0.02) {
      for (double y = -0.3; y <= 0.3; y += 0.02) {
        double closest = 1e9, first = -1;
        for (int i = 0; i <= 2000; ++i) {
          const double t = t_end * i / 2000;
          const double d = Norm(Vec2{x, y} - IntegrateArc(a, t).Position());
          closest = std::min(closest, d);
          if (first < 0 && d <= reach) first = t;
        }
        if (std::abs(closest - reach) < 1e-3) continue;  // grazing: the sampling cannot tell
        const double t = ReachTime({x, y}, a, t_end, reach);
        if (closest < reach) {
          ++reached;
          EXPECT_NEAR(t, first, 2e-3) << x << " " << y << " v " << a.v << " w " << a.omega;
        } else {
          ++missed;
          EXPECT_LT(t, 0) << x << " " << y << " v " << a.v << " w " << a.omega;
        }
      }
    }
  }
  EXPECT_GT(reached, 100);
  EXPECT_GT(missed, 1000);
}

TEST(Kinematics, HindsightIsTheStepThatGoalWouldHaveHad) {
  // The robot's path does not depend on the goal: the motion of one step, seen from any other
  // goal (reached on the way, still ahead, or lost), is exactly the step from that goal.
  const StateGrid states(StateGridDef{});
  const ActionGridDef actions;
  const Action a{0.4, 1.5};
  const StepResult driven = Step(states, actions, {1.0, 0.4}, a);
  ASSERT_EQ(driven.outcome, Outcome::kContinue);
  ASSERT_TRUE(driven.motion.has_value());
  int outcomes[3] = {0, 0, 0};
  for (double x = -0.2; x <= 1.6; x += 0.05) {
    for (double y = -1.2; y <= 1.2; y += 0.05) {
      const StepResult direct = Step(states, actions, {x, y}, a);
      const StepResult hindsight = SameMotion(states, actions, {x, y}, a, *driven.motion);
      ++outcomes[static_cast<int>(direct.outcome)];
      EXPECT_EQ(hindsight.outcome, direct.outcome);
      EXPECT_EQ(hindsight.next, direct.next);
      EXPECT_EQ(hindsight.time, direct.time);
      EXPECT_EQ(hindsight.goal.x, direct.goal.x);
      EXPECT_EQ(hindsight.goal.y, direct.goal.y);
    }
  }
  for (int n : outcomes) EXPECT_GT(n, 0);
}

TEST(Grid, StatesCoverTheFieldAndRingsGrow) {
  StateGrid g(StateGridDef{});
  EXPECT_EQ(g.StateOf({0.01, 0}), g.Terminal());
  EXPECT_EQ(g.StateOf({2.0, 0}), StateGrid::kOutside);
  EXPECT_EQ(g.StateOf({-1.0, 0}), StateGrid::kOutside);  // behind: outside a 240 degree span
  EXPECT_EQ(g.StateOf({NAN, 0}), StateGrid::kOutside);   // a goal that is not a number is nowhere on the grid
  EXPECT_EQ(g.StateOf({INFINITY, 0}), StateGrid::kOutside);
  for (int s = 0; s < g.Count(); ++s) EXPECT_EQ(g.StateOf(g.Centre(s)), s);
  EXPECT_NEAR((g.Outer(11) - g.Inner(11)) / (g.Outer(0) - g.Inner(0)), 4.0, 1e-9);
  EXPECT_NEAR(g.Outer(11), 1.5, 1e-12);
}

TEST(Grid, ActionsSpanTheLimits) {
  ActionGrid a(ActionGridDef{});
  EXPECT_EQ(a.Count(), 77);
  EXPECT_EQ(a.Get(0).v, 0);
  EXPECT_NEAR(a.Get(a.Count() - 1).v, 0.6, 1e-12);
  EXPECT_NEAR(a.Get(a.Count() - 1).omega, DegToRad(300), 1e-12);
  EXPECT_EQ(a.Nearest(0.59, 0.01), a.Index(6, 5));
  EXPECT_EQ(a.Neighbours(0).size(), 3u);
}

}  // namespace
}  // namespace mbl::learn
