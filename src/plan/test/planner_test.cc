// The planner as a goal-module: steps in order, retries, skips, aborts, handing over at rest,
// and the plan's shared memory (where it started).
#include "plan/planner.h"

#include <gtest/gtest.h>

#include <map>

#include "core/error.h"

namespace mbl {
namespace {

// Ends after `ticks` ticks with `status` (kFailed: stuck).
class Fixed final : public GoalModule {
 public:
  Fixed(std::string name, int ticks, ModuleStatus status) : name_(std::move(name)), ticks_(ticks), end_(status) {}
  const std::string& Name() const override { return name_; }
  Command Tick(const SensorData&) override {
    if (--ticks_ <= 0) status_ = end_;
    return {0.5, 0.1, 0.2};
  }
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override {
    return status_ == ModuleStatus::kFailed ? FailReason::kStuck : FailReason::kNone;
  }
  void Abort() override { status_ = ModuleStatus::kFailed; }

 private:
  std::string name_;
  int ticks_;
  ModuleStatus end_, status_ = ModuleStatus::kRunning;
};

Recipe RecipeOf(const std::string& yaml) { return ParseRecipe(yaml, "test.yaml"); }

struct PlanRun {
  std::vector<Command> commands;
  PlanResult result;
  ModuleStatus status;
};

// Modules: "ok" succeeds after 3 ticks; "bad" fails after 2; "flaky" fails on its first attempt.
PlanRun RunPlan(const std::string& yaml) {
  std::map<std::string, int> made;
  Planner planner(RecipeOf(yaml), [&](const RecipeStep& step, const PlanMemory&) -> std::unique_ptr<GoalModule> {
    const int n = made[step.module]++;
    if (step.module == "ok") return std::make_unique<Fixed>("ok", 3, ModuleStatus::kSucceeded);
    if (step.module == "bad") return std::make_unique<Fixed>("bad", 2, ModuleStatus::kFailed);
    if (step.module == "flaky")
      return std::make_unique<Fixed>("flaky", 2, n <= 1 ? ModuleStatus::kFailed : ModuleStatus::kSucceeded);
    return nullptr;
  });
  PlanRun run;
  SensorData data;
  for (int tick = 0; tick < 100 && planner.Status() == ModuleStatus::kRunning; ++tick) {
    data.time = 0.02 * tick;
    run.commands.push_back(planner.Tick(data));
  }
  run.result = planner.Result();
  run.status = planner.Status();
  return run;
}

TEST(Planner, RunsItsStepsInOrderAndHandsOverAtRest) {
  const PlanRun r = RunPlan("steps:\n  - module: ok\n  - module: ok\n");
  EXPECT_EQ(r.status, ModuleStatus::kSucceeded);
  EXPECT_TRUE(r.result.succeeded);
  ASSERT_EQ(r.result.outcomes.size(), 2u);
  EXPECT_EQ(r.commands.size(), 6u);
  EXPECT_EQ(r.commands[2].v, 0);  // the tick a module ends: at rest, camera as commanded
  EXPECT_EQ(r.commands[2].camera_pan, 0.2);
  EXPECT_EQ(r.commands[3].v, 0.5);
  EXPECT_NEAR(r.result.outcomes[0].end_time, 0.04, 1e-12);
  EXPECT_NEAR(r.result.outcomes[1].start_time, 0.06, 1e-12);  // the next tick
}

TEST(Planner, RetriesSkipsAndAborts) {
  const PlanRun retried = RunPlan("steps:\n  - module: flaky\n    on_failure: retry\n    retries: 1\n  - module: ok\n");
  EXPECT_TRUE(retried.result.succeeded);
  ASSERT_EQ(retried.result.outcomes.size(), 3u);
  EXPECT_EQ(retried.result.outcomes[0].status, ModuleStatus::kFailed);
  EXPECT_EQ(retried.result.outcomes[1].attempt, 2);

  const PlanRun skipped = RunPlan("steps:\n  - module: bad\n    on_failure: skip\n  - module: ok\n");
  EXPECT_TRUE(skipped.result.succeeded);
  EXPECT_EQ(skipped.result.outcomes.size(), 2u);

  const PlanRun aborted = RunPlan("steps:\n  - module: bad\n  - module: ok\n");
  EXPECT_FALSE(aborted.result.succeeded);
  EXPECT_EQ(aborted.status, ModuleStatus::kFailed);
  EXPECT_EQ(aborted.result.outcomes.size(), 1u);
  EXPECT_EQ(aborted.result.outcomes[0].reason, FailReason::kStuck);
}

TEST(Planner, AnUnknownModuleIsReportedWithItsLineBeforeAnythingRuns) {
  try {
    RunPlan("steps:\n  - module: ok\n  - module: nowhere\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos);
  }
}

TEST(Planner, ModulesShareWhereThePlanStarted) {
  std::vector<Pose2> starts;
  Planner planner(RecipeOf("steps:\n  - module: a\n  - module: b\n"), [&](const RecipeStep&, const PlanMemory& m) {
    starts.push_back(m.start);
    return std::make_unique<Fixed>("m", 1, ModuleStatus::kSucceeded);
  });
  SensorData data;
  data.odometry = {1, 2, 0.5};
  planner.Tick(data);
  data.odometry = {3, 4, 0};
  planner.Tick(data);
  ASSERT_EQ(starts.size(), 4u);  // two to validate, two to run
  EXPECT_EQ(starts[2].x, 1);
  EXPECT_EQ(starts[3].x, 1);
  EXPECT_EQ(starts[3].y, 2);
}

}  // namespace
}  // namespace mbl
