#pragma once
// The trace line of a tick (`mbl run --trace`, the console's echo): time, odometry pose, the
// chosen rule (0-based, as in the decision JSON), its action, probability, and the interim goal.
#include <string>

#include "record/frame.h"

namespace mbl::record {

/// "" when no rule other than "-" (continue) was chosen; no newline.
std::string TraceLine(const Frame& frame);

}  // namespace mbl::record
