#pragma once
// Thread: the recent path of the robot in the odometry frame (dissertation 2.4.1). Each point
// records whether any area of interest was visible there (light blue) or not (tea) — a run of
// tea points hints at a dead end. A fixed ring of points; updates allocate nothing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "robot/geometry.h"

namespace mbl {

struct ThreadPoint {
  int32_t x_mm = 0;                                                 ///< mm, odometry frame
  int32_t y_mm = 0;                                                 ///< mm, odometry frame
  bool interest = false;                                            ///< an area of interest was visible from here
  Vec2 Position() const { return {x_mm / 1000.0, y_mm / 1000.0}; }  ///< m
};

class Thread {
 public:
  static constexpr size_t kCapacity = 512;

  /// `spacing_mm`: a point is added each time the robot has moved this far from the last one.
  explicit Thread(int spacing_mm = 50) : spacing_mm_(spacing_mm) {}

  /// Adds the current odometry position when far enough from the last point. While the robot
  /// stays near the newest point, seeing an area of interest there marks it.
  void Update(const Pose2& odometry, bool interest_visible);
  void Clear() { size_ = 0; }

  size_t Size() const { return size_; }
  /// The age-th newest point (0 = newest), age < Size().
  ThreadPoint Recent(size_t age) const {
    const size_t i = (head_ + kCapacity - age) % kCapacity;
    return {x_mm_[i], y_mm_[i], interest_[i] != 0};
  }
  /// Every point's position (m, ThreadPoint::Position) and interest flag, in storage order (not
  /// by age), as columns: DEAD_END counts over all points every tick, and columns vectorise.
  std::span<const double> StoredX() const { return {x_m_.data(), size_}; }
  std::span<const double> StoredY() const { return {y_m_.data(), size_}; }
  std::span<const uint8_t> StoredInterest() const { return {interest_.data(), size_}; }
  /// m of path, counted back from the newest point, since an area of interest was last visible
  /// (the whole thread's length when none was).
  double LengthWithoutInterest() const;

 private:
  int spacing_mm_;
  // The points as columns (storage order), so that scans over all of them vectorise; the metres
  // are ThreadPoint::Position of the millimetres, kept because DEAD_END reads them every tick.
  std::array<int32_t, kCapacity> x_mm_{}, y_mm_{};
  std::array<double, kCapacity> x_m_{}, y_m_{};
  std::array<uint8_t, kCapacity> interest_{};
  size_t head_ = 0;  // index of the newest point
  size_t size_ = 0;
};

}  // namespace mbl
