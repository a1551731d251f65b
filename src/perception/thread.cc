#include "perception/thread.h"

#include <cmath>

namespace mbl {

void Thread::Update(const Pose2& odometry, bool interest_visible) {
  const ThreadPoint here{static_cast<int32_t>(std::lround(odometry.x * 1000.0)),
                         static_cast<int32_t>(std::lround(odometry.y * 1000.0)), interest_visible};
  if (size_ > 0) {
    const int64_t dx = here.x_mm - x_mm_[head_], dy = here.y_mm - y_mm_[head_];
    if (dx * dx + dy * dy < static_cast<int64_t>(spacing_mm_) * spacing_mm_) {  // (exact, no hypot)
      interest_[head_] |= static_cast<uint8_t>(interest_visible);
      return;
    }
    head_ = (head_ + 1) % kCapacity;
  }
  x_mm_[head_] = here.x_mm;
  y_mm_[head_] = here.y_mm;
  x_m_[head_] = here.Position().x;
  y_m_[head_] = here.Position().y;
  interest_[head_] = here.interest;
  if (size_ < kCapacity) ++size_;
}

double Thread::LengthWithoutInterest() const {
  double length = 0;
  for (size_t age = 0; age + 1 < size_ && !Recent(age).interest; ++age) {
    length += Norm(Recent(age).Position() - Recent(age + 1).Position());
  }
  return length;
}

}  // namespace mbl
