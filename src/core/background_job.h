#pragma once
// BackgroundJob: one task at a time on a thread of its own, so that work whose result is needed
// only some ticks later (a camera frame's rendering, its vision) overlaps the control loop on a
// second core. Determinism stays with the caller: it starts a task and waits for it at a fixed
// later point, never polls, so which core was faster never changes a result. The thread starts
// with the first task; the destructor waits for the running task and joins.
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace mbl {

class BackgroundJob {
 public:
  BackgroundJob() = default;
  BackgroundJob(const BackgroundJob&) = delete;
  BackgroundJob& operator=(const BackgroundJob&) = delete;
  ~BackgroundJob();

  /// Runs `task` in the background; waits first for the task before (and rethrows what it threw).
  void Start(std::function<void()> task);
  /// Returns once the task started last has finished (at once when none runs); rethrows what it threw.
  void Wait();

 private:
  void Loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::function<void()> task_;
  std::atomic<bool> busy_ = false;  // (read without the lock while Wait spins)
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: it starts after, and is joined before, the state above goes
};

}  // namespace mbl
