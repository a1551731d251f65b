#include "record/trace.h"

#include <cstdio>

namespace mbl::record {

std::string TraceLine(const Frame& f) {
  const Decision& d = f.decision;
  if (d.chosen < 0 || f.action == "-") return "";
  char line[256];
  int n = std::snprintf(line, sizeof line, "t=%8.2f odo=(%6.2f,%6.2f,%5.0f) rule #%-2d %-5s p=%.2f of %d%s", f.time,
                        f.odometry.x, f.odometry.y, RadToDeg(f.odometry.theta), d.chosen, f.action.c_str(),
                        d.Probability(d.chosen), d.competing, f.effect ? "" : " (no effect)");
  const FrameGoal& g = f.interim;
  if (g.kind == "heading") {
    n += std::snprintf(line + n, sizeof line - static_cast<size_t>(n), " -> heading %.0f", RadToDeg(g.heading));
  } else if (g.kind == "point") {
    n += std::snprintf(line + n, sizeof line - static_cast<size_t>(n), " -> point (%.2f,%.2f)", g.point.x, g.point.y);
  }
  return std::string(line,
                     static_cast<size_t>(std::max(n, 0)) < sizeof line ? static_cast<size_t>(n) : sizeof line - 1);
}

}  // namespace mbl::record
