// Learning in the simulator: the goal-module with tables/learning.mbt, LEARN goals, Box2D.
#include "app/sim_training.h"

#include <gtest/gtest.h>

#include "sim/scene_loader.h"

namespace mbl::app {
using namespace learn;
namespace {

struct Trained {
  QTable table;
  SimTrainingResult result;
};

Trained Train(double seconds, uint64_t seed, int max_episode_steps = 60) {
  const RobotSpec robot = LoadRobot("S4Y");
  LearnParams params;
  params.replay = 4;
  params.max_episode_steps = max_episode_steps;
  QLearner learner(DefaultProblem(robot), params, seed);
  const SimTrainingResult r = TrainInSimulator(learner, robot, seconds, seed);
  return {learner.Table(), r};
}

TEST(SimTraining, LearnGoalsAreDrivenAndLearntFrom) {
  const Trained t = Train(120, 1);
  // 120 s of 0.25 s actions (13 control ticks each): several hundred steps, many goals.
  EXPECT_GT(t.result.steps, 300);
  EXPECT_LE(t.result.steps, 120 / 0.26 + 1);
  EXPECT_GT(t.result.episodes, 20);
  EXPECT_EQ(t.result.goals_cancelled, 0);  // LEARN goals are the learner's to end
  EXPECT_EQ(t.result.collisions, 0);       // an empty world
  EXPECT_NEAR(t.result.sim_seconds, 120, 0.05);
  EXPECT_EQ(t.table.trained_steps, t.result.steps);
  // Some state learnt a time-to-go better than the pessimistic initial value.
  const ProblemDef def = t.table.Def();
  const StateGrid states(def.states);
  int improved = 0;
  for (int s = 0; s < states.Count(); ++s) improved += t.table.Value(s) > def.q_init + 1e-9;
  EXPECT_GT(improved, 10);
}

TEST(SimTraining, EpisodesCutShortGiveTheGoalUp) {
  // One step per episode: every goal is given up after one action, and LEARN sets the next.
  const Trained t = Train(30, 2, 1);
  EXPECT_GT(t.result.episodes, 50);
  EXPECT_GE(t.result.steps, t.result.episodes - 1);
  EXPECT_LE(t.result.steps, t.result.episodes);
}

TEST(SimTraining, SameSeedSameTable) {
  const Trained a = Train(40, 7), b = Train(40, 7), c = Train(40, 8);
  EXPECT_EQ(a.result.steps, b.result.steps);
  const StateGrid states(a.table.Def().states);
  const ActionGrid actions(a.table.Def().actions);
  bool same = true, differs = false;
  for (int s = 0; s < states.Count(); ++s) {
    for (int k = 0; k < actions.Count(); ++k) {
      same = same && a.table.Q(s, k) == b.table.Q(s, k);
      differs = differs || a.table.Q(s, k) != c.table.Q(s, k);
    }
  }
  EXPECT_TRUE(same);
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace mbl::app
