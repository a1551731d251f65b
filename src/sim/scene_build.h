#pragma once
// Helpers the scene parsers share (internal to mbl_sim): grid walls, cans and boxes, warnings.
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sim/world.h"

namespace mbl {

/// Unit wall pieces on a grid of square cells (grid units, y up), merged into maximal straight
/// walls so that corridors are single segments (fewer seams for physics and ray casting).
class GridWalls {
 public:
  /// The wall along grid line y = `y` from x = `x` to x + 1.
  void AddHorizontal(int x, int y) { horizontal_.insert({y, x}); }
  /// The wall along grid line x = `x` from y = `y` to y + 1.
  void AddVertical(int x, int y) { vertical_.insert({x, y}); }
  /// Merged walls in metres; default thickness, height and colour from Wall{}.
  std::vector<Wall> ToWalls(double cell) const;

 private:
  std::set<std::pair<int, int>> horizontal_;  // (y, x)
  std::set<std::pair<int, int>> vertical_;    // (x, y)
};

/// A red goal can standing at `pose`.
WorldObject MakeCan(Pose2 pose, const std::string& model = "can");
/// A pushable box standing at `pose`.
WorldObject MakeBox(Pose2 pose, const std::string& model);
/// A fixed post 6 cm across and 25 cm tall, in `colour` (the `.sim` line `post x y R G B`).
WorldObject MakePost(Vec2 position, Rgb colour);
/// Adds a red goal can to the world and its position to the goals.
void AddGoalCan(WorldModel& world, Pose2 pose, const std::string& model = "can");

void Warn(WorldModel& world, const std::string& file, int line, int column, const std::string& message);

/// The most walls (after merging) and objects a scene may have: far beyond any warehouse or
/// 32 x 32 maze (a few thousand walls), and within what a run handles in seconds.
inline constexpr size_t kMaxWalls = 20000;
inline constexpr size_t kMaxObjects = 1000;

/// Makes a loaded scene safe to simulate: walls that overlap on one line (duplicates among
/// them) with the same thickness, height and colour become one wall (the first's place in the
/// list; walls that only touch are left as they are); an object that overlaps an earlier one is
/// left out (the contact solver cannot separate stacked bodies); each with a warning against
/// `file`. Throws InputError when the scene is still larger than kMaxWalls or kMaxObjects.
void FinishScene(WorldModel& world, const std::string& file);

/// The file name without directories and extension, for WorldModel::name.
std::string SceneName(const std::string& filename);

}  // namespace mbl
