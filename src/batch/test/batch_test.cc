#include "batch/batch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>

namespace mbl::batch {
namespace {

// (Under MPI this runs as rank 0 of 1: the CLI tests run mbl under mpirun.)
TEST(Batch, EveryJobOnceInTheGivenOrderOnOneThread) {
  std::vector<size_t> order, started;
  Hooks hooks;
  hooks.run = [](size_t job) { return nlohmann::json(job * job); };
  hooks.started = [&](size_t job, int rank, int) {
    EXPECT_EQ(rank, 0);
    started.push_back(job);
  };
  hooks.finished = [&](const Finished& f) {
    EXPECT_EQ(f.result.get<size_t>(), f.job * f.job);
    order.push_back(f.job);
  };
  const Stats stats = batch::Run({4, 2, 0, 3, 1}, 1, hooks);
  EXPECT_EQ(started, (std::vector<size_t>{4, 2, 0, 3, 1}));
  EXPECT_EQ(order, started);
  EXPECT_EQ(stats.wait_s.size(), 5u);
}

TEST(Batch, ManyThreadsRunEachJobOnce) {
  std::atomic<int> runs{0};
  std::set<size_t> finished;
  Hooks hooks;
  hooks.run = [&](size_t job) {
    ++runs;
    return nlohmann::json(job);
  };
  hooks.finished = [&](const Finished& f) { EXPECT_TRUE(finished.insert(f.job).second); };
  std::vector<size_t> jobs(200);
  for (size_t i = 0; i < jobs.size(); ++i) jobs[i] = i;
  (void)batch::Run(jobs, 4, hooks);
  EXPECT_EQ(runs, 200);
  EXPECT_EQ(finished.size(), 200u);
}

TEST(Batch, AFailingJobStopsTheBatchAndIsNamed) {
  std::atomic<int> runs{0};
  Hooks hooks;
  hooks.run = [&](size_t job) -> nlohmann::json {
    ++runs;
    if (job == 3) throw std::runtime_error("boom");
    return job;
  };
  hooks.describe = [](size_t job) { return "seed " + std::to_string(job + 1); };
  try {
    (void)batch::Run({0, 1, 2, 3, 4, 5, 6, 7}, 1, hooks);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "seed 4 failed on rank 0: boom");
  }
  EXPECT_EQ(runs, 4);  // none handed out after it
}

TEST(Batch, AFailingHookStopsTheBatch) {
  Hooks hooks;
  hooks.run = [](size_t job) { return nlohmann::json(job); };
  hooks.finished = [](const Finished& f) {
    if (f.job == 2) throw std::runtime_error("log.jsonl: cannot write the results log: No space left on device");
  };
  try {
    (void)batch::Run({0, 1, 2, 3, 4}, 2, hooks);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "log.jsonl: cannot write the results log: No space left on device");
  }
}

TEST(Batch, NothingToDo) {
  Hooks hooks;
  hooks.run = [](size_t) -> nlohmann::json { throw std::logic_error("no job"); };
  EXPECT_TRUE(batch::Run({}, 2, hooks).wait_s.empty());
}

TEST(Batch, DescribeWaits) {
  EXPECT_EQ(DescribeWaits({}), "-");
  EXPECT_EQ(DescribeWaits({0.001, 0.0001, 0.0003}), "0.467 / 0.300 / 1.000 / 1.000 ms");
}

}  // namespace
}  // namespace mbl::batch
