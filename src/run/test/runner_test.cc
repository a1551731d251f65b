// The tick loop on a robot and a goal-module made for the test: order of sense / tick / act,
// what observers receive, when it stops, and that nobody pays for frames nobody observes.
#include "run/runner.h"

#include <gtest/gtest.h>

#include <vector>

namespace mbl {
namespace {

// Moves 0.1 m along x per sensed tick at v = 1; knows its true pose, bumps at x >= 1.
class LineRobot final : public Robot {
 public:
  SensorData Sense() override {
    if (sensed_) {
      time_ += 0.02;
      x_ += 0.1 * v_;
      if (x_ >= 1 && !bumped_) bumped_ = true;
    }
    sensed_ = true;
    SensorData d;
    d.time = time_;
    d.odometry = {x_, 0, 0};
    d.psd = {{time_, 1 - x_}};
    ++senses;
    return d;
  }
  void Act(const Command& c) override {
    v_ = c.v;
    acts.push_back(c);
  }
  std::optional<GroundTruth> Truth() const override {
    return truth ? std::optional<GroundTruth>({{x_, 0, 0}, bumped_ ? 1 : 0, {}}) : std::nullopt;
  }

  bool truth = true;
  int senses = 0;
  std::vector<Command> acts;

 private:
  bool sensed_ = false, bumped_ = false;
  double time_ = 0, x_ = 0, v_ = 0;
};

// Drives at 1 m/s until odometry says x >= `stop`, then succeeds.
class DriveTo final : public GoalModule {
 public:
  explicit DriveTo(double stop) : stop_(stop) {}
  const std::string& Name() const override { return name_; }
  Command Tick(const SensorData& data) override {
    seen.push_back(data.time);
    if (data.odometry.x >= stop_ - 1e-9) status_ = ModuleStatus::kSucceeded;
    return {status_ == ModuleStatus::kRunning ? 1.0 : 0.0, 0, {}};
  }
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return FailReason::kNone; }
  void Abort() override { status_ = ModuleStatus::kFailed; }
  void Describe(record::Frame& f) const override {
    ++described;
    f.action = "DRIVE";
  }

  std::vector<double> seen;
  mutable int described = 0;

 private:
  std::string name_ = "drive_to";
  double stop_;
  ModuleStatus status_ = ModuleStatus::kRunning;
};

TEST(Runner, TicksUntilTheGoalModuleEndsAndScoresWithGroundTruth) {
  LineRobot robot;
  DriveTo module(0.5);
  Runner runner(robot, module);
  const RunSummary s = runner.Run();
  EXPECT_EQ(s.status, ModuleStatus::kSucceeded);
  EXPECT_EQ(s.ticks, 6u);  // x = 0, 0.1, ..., 0.5
  EXPECT_EQ(module.seen.size(), 6u);
  EXPECT_NEAR(s.sim_time, 0.1, 1e-12);
  EXPECT_NEAR(s.path_length, 0.5, 1e-12);
  EXPECT_EQ(s.collisions, 0);
  EXPECT_EQ(robot.senses, 6);  // no packet is sensed after the module ended
  ASSERT_EQ(robot.acts.size(), 6u);
  EXPECT_EQ(robot.acts.back().v, 0);  // the last command is the one that ended it
  EXPECT_FALSE(runner.Step());        // and nothing runs after the end
  EXPECT_EQ(robot.acts.size(), 6u);
  EXPECT_EQ(module.described, 0);  // nobody observed: no frame was filled
}

TEST(Runner, ObserversGetEveryTicksCompleteFrame) {
  LineRobot robot;
  DriveTo module(0.3);
  Runner runner(robot, module);
  std::vector<record::Frame> frames;
  runner.AddObserver([&](const record::Frame& f) { frames.push_back(f); });
  runner.Run();
  ASSERT_EQ(frames.size(), 4u);
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].index, i);
    EXPECT_NEAR(frames[i].time, 0.02 * static_cast<double>(i), 1e-12);
    EXPECT_NEAR(frames[i].odometry.x, 0.1 * static_cast<double>(i), 1e-12);
    EXPECT_NEAR(frames[i].true_pose.x, 0.1 * static_cast<double>(i), 1e-12);
    EXPECT_EQ(frames[i].action, "DRIVE");  // the goal-module's part
    EXPECT_EQ(frames[i].module, "drive_to");
    ASSERT_EQ(frames[i].psd.size(), 1u);
  }
  EXPECT_EQ(frames[0].command.v, 1.0);
  EXPECT_EQ(frames[0].status, "running");
  EXPECT_EQ(frames.back().status, "succeeded");
  EXPECT_EQ(frames.back().command.v, 0.0);
}

TEST(Runner, ARobotWithoutGroundTruthRunsAndScoresNothing) {
  LineRobot robot;
  robot.truth = false;
  DriveTo module(1.2);
  Runner runner(robot, module);
  const RunSummary s = runner.Run();
  EXPECT_EQ(s.status, ModuleStatus::kSucceeded);
  EXPECT_EQ(s.path_length, 0);
  EXPECT_EQ(s.collisions, 0);
}

TEST(Runner, StepsOneTickAtATime) {
  LineRobot robot;
  DriveTo module(0.2);
  Runner runner(robot, module);
  EXPECT_EQ(runner.Data().time, 0);
  EXPECT_TRUE(runner.Step());
  EXPECT_NEAR(runner.Data().time, 0.02, 1e-12);  // the next tick's packet
  EXPECT_TRUE(runner.Step());
  EXPECT_FALSE(runner.Step());
  EXPECT_TRUE(runner.Finished());
  EXPECT_EQ(runner.Summary().ticks, 3u);
}

}  // namespace
}  // namespace mbl
