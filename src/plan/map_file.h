#pragma once
// World memory files (`--map-in`, `--map-out`): ROS's map_server format, so that RViz, Nav2 and
// map_server read MBL's maps and MBL reads theirs. FILE.yaml names the image and its geometry:
//
//   image: map.pgm          # beside the YAML; binary PGM (P5), row 0 at the top (largest y)
//   mode: trinary           # 0 (black) occupied, 254 free, 205 unknown
//   resolution: 0.05        # m per pixel
//   origin: [x, y, 0.0]     # m: the bottom-left pixel's outer corner (yaw must be 0)
//   negate: 0
//   occupied_thresh: 0.65   # a pixel whose occupancy (255 - value) / 255 exceeds this is occupied
//   free_thresh: 0.196      # below this, free (so 205, at 0.196, is unknown)
//   mbl_correction: [x, y, theta]  # MBL's: the believed frame against the odometry (omitted: none)
//   mbl_places: {box: [x, y], target: [x, y], goal: [x, y]}  # MBL's: places seen (m; names of
//                                                            # letters, digits and '_')
// Without occupied_thresh and free_thresh: 0.65 and 0.196.
#include <functional>
#include <string>

#include "run/world_memory.h"

namespace mbl {

/// At most this many cells a side (a 200 m warehouse at 5 cm).
inline constexpr int kMaxMapCells = 4000;

/// Reads FILE.yaml and its image; InputError naming the file (and line) for anything unexpected.
WorldMemory LoadWorldMemory(const std::string& yaml_path);
/// The same from the YAML's text; `read_image(path)` gives the bytes of the image it names (the
/// path made relative to `yaml_path`'s directory) or throws InputError.
WorldMemory ParseWorldMemory(const std::string& yaml_text, const std::string& yaml_path,
                             const std::function<std::string(const std::string&)>& read_image);
/// Writes FILE.yaml and FILE.pgm beside it (each atomically); InputError when it cannot.
void SaveWorldMemory(const WorldMemory& memory, const std::string& yaml_path);

}  // namespace mbl
