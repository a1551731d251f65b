#pragma once
// Pacer: runs a simulation against the wall clock for `--speed 1|K|max`. It belongs to the runner
// (the command line), not to the simulation: it only decides how long the runner waits between
// steps and never touches simulated state, so the speed cannot change what the robot perceives.
#include <chrono>
#include <string>

namespace mbl {

class Pacer {
 public:
  /// `speed`: simulated seconds per wall-clock second; +infinity runs as fast as possible.
  explicit Pacer(double speed) : speed_(speed) {}

  /// Blocks until the wall clock has caught up with simulated time `sim_time` (s). The first call
  /// sets the reference; later calls sleep until (sim_time - first) / speed has elapsed.
  void WaitUntil(double sim_time);

  double Speed() const { return speed_; }

 private:
  double speed_;
  bool started_ = false;
  double sim_start_ = 0;
  std::chrono::steady_clock::time_point wall_start_;
};

/// Parses a `--speed` value: a positive number, or "max" (+infinity). Throws InputError
/// ("<command line>") otherwise.
double ParseSpeed(const std::string& text);

}  // namespace mbl
