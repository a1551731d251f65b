#include "run/pacer.h"

#include <cmath>
#include <limits>
#include <thread>

#include "core/error.h"

namespace mbl {

void Pacer::WaitUntil(double sim_time) {
  if (!std::isfinite(speed_)) return;
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    sim_start_ = sim_time;
    wall_start_ = now;
    return;
  }
  const auto due = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>((sim_time - sim_start_) / speed_));
  if (due > now) std::this_thread::sleep_until(due);
}

double ParseSpeed(const std::string& text) {
  if (text == "max") return std::numeric_limits<double>::infinity();
  size_t used = 0;
  double speed = 0;
  try {
    speed = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(speed > 0) || !std::isfinite(speed))
    throw InputError({"<command line>"}, "--speed must be a positive number or 'max', not '" + text + "'");
  return speed;
}

}  // namespace mbl
