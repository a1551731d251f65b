#pragma once
// A top view of a world as SVG: floor, walls with their thickness and colour, boxes, cans, goals
// and the robot at its start pose with a heading arrow.
#include <string>
#include <string_view>

#include "sim/world.h"

namespace mbl {

struct SvgOptions {
  double px_per_m = 200;  ///< drawing scale
  double margin = 0.1;    ///< m around the world's bounds
  /// Extra SVG elements drawn on top, in world coordinates (metres, y up), e.g. a driven path.
  std::string overlay;
};

/// The complete SVG document.
std::string WorldToSvg(const WorldModel& world, const SvgOptions& options = {});

}  // namespace mbl
