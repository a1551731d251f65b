#include "core/background_job.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace mbl {
namespace {

TEST(BackgroundJob, WaitReturnsOnceTheTaskHasRun) {
  BackgroundJob job;
  job.Wait();  // nothing started: returns at once
  std::vector<int> done;
  for (int i = 0; i < 100; ++i) {
    job.Start([&done, i] { done.push_back(i); });
    job.Wait();
    ASSERT_EQ(done.size(), static_cast<size_t>(i + 1));
  }
}

TEST(BackgroundJob, StartWaitsForTheTaskBefore) {
  BackgroundJob job;
  unsigned value = 0;
  for (int i = 0; i < 100; ++i) job.Start([&value] { value = value * 3 + 1; });  // never two at once
  job.Wait();
  unsigned expected = 0;
  for (int i = 0; i < 100; ++i) expected = expected * 3 + 1;
  EXPECT_EQ(value, expected);
}

TEST(BackgroundJob, ATasksErrorReachesTheNextWaitOrStart) {
  BackgroundJob job;
  job.Start([] { throw std::runtime_error("render failed"); });
  EXPECT_THROW(job.Wait(), std::runtime_error);
  job.Wait();  // reported once
  job.Start([] { throw std::runtime_error("again"); });
  EXPECT_THROW(job.Start([] {}), std::runtime_error);
}

TEST(BackgroundJob, TheDestructorWaitsForTheRunningTask) {
  bool ran = false;
  {
    BackgroundJob job;
    job.Start([&ran] { ran = true; });
  }
  EXPECT_TRUE(ran);
}

}  // namespace
}  // namespace mbl
