#pragma once
// Localizer: keeps the pose the navigation module believes in line with what it has seen. Wheel
// odometry drifts (slip, wheel diameters and wheel base a little off: degrees per turn), and a
// grid kept in a drifting frame smears every wall it has seen. So each camera frame, the
// obstacle points the spatial map holds fresh (the frame's floor boundary, the PSDs' echoes of
// the last few centimetres) are matched against the surfaces seen before (point-to-line
// matching against a grid of hit statistics, as the normal distributions transform does),
// weighted against the odometry's own uncertainty, which grows with motion (an extended Kalman
// filter's update, with the matched points as its measurement), then added to those surfaces.
// Heading drifts fastest (a wheel base a little off costs a degree or two per turn) and
// point-to-line matches in new territory hardly see it; but a warehouse's or a maze's walls
// meet at right angles. So when the walls seen over the first frames (while odometry is still
// good) lie along two perpendicular directions, every straight run of boundary points of a
// later frame that lies near one of them measures the heading too (a Manhattan-world
// constraint); where the walls are not rectilinear (curved or angled worlds) none is used.
// The belief is the odometry pose through a correction the matches update; the explorer's grid,
// the thread, the interim goals and the drivers all live in the belief's frame.
// No loop closure: a place revisited after a long drift through unmapped space is matched to
// the surfaces nearest the belief.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "nav/explore_map.h"
#include "perception/spatial_map.h"
#include "robot/geometry.h"

namespace mbl {

class Localizer {
 public:
  Localizer();

  /// The believed pose for an odometry pose.
  Pose2 Belief(const Pose2& odometry) const;
  /// The odometry moved to `odometry`: the belief's uncertainty grows with the motion.
  void Predict(const Pose2& odometry);
  /// Matches the fresh obstacle points of `map` (robot frame), seen from Belief(odometry),
  /// against the surfaces seen so far, corrects the belief, and adds the points to the
  /// surfaces. Returns whether enough points matched to correct.
  bool Match(const Pose2& odometry, const SpatialMap& map);

  /// The correction: belief = correction composed with odometry.
  const Pose2& Correction() const { return correction_; }
  /// Starts from a correction an earlier module arrived at (WorldMemory::correction).
  void SetCorrection(const Pose2& correction) { correction_ = correction; }
  /// Standard deviations of the belief (m, m, rad).
  std::array<double, 3> Sigma() const;
  int64_t Matches() const { return matches_; }  ///< frames that corrected the belief
  /// The walls' direction (rad, modulo 90 degrees) once it is known to be rectilinear.
  std::optional<double> WallDirection() const { return grid_direction_; }

 private:
  // Hits in a cell, relative to its centre (m): count and first and second moments.
  struct Cell {
    float n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  };
  struct Point {
    Vec2 p;            // robot frame, m
    double sigma = 0;  // m, the sensor's standard deviation at this range
    int bin = 0;
    bool camera = false;
  };
  struct Segment {
    double angle = 0;   // rad, robot frame, of the line's direction
    double weight = 0;  // 1 / rad^2
  };
  void FindSegments();
  void LearnDirection(double heading);
  void Add(Vec2 world);
  // The surface near `world`: a line through `mean` with unit `normal`, from the hits in the
  // 3 x 3 cells around it; false where there are too few or they do not lie along a line.
  bool Surface(Vec2 world, Vec2& mean, Vec2& normal) const;
  static int CellIndex(Vec2 world);  // ExploreMap::Index, -1 off the grid or on its border

  Pose2 correction_;
  Pose2 last_odometry_;
  bool started_ = false;
  std::array<double, 3> variance_{0, 0, 0};  // of the belief: x, y (m^2), theta (rad^2)
  std::vector<int32_t> index_;               // per cell of the explorer's grid geometry: into cells_, -1 for none
  std::vector<Cell> cells_;
  std::vector<Point> points_;  // scratch
  std::vector<Segment> segments_;
  // The walls' directions modulo 90 degrees, as the resultant of (cos 4a, sin 4a) of the
  // segments of the first frames, and the direction once settled.
  double direction_c_ = 0, direction_s_ = 0, direction_weight_ = 0;
  int direction_frames_ = 0;
  std::optional<double> grid_direction_;
  int64_t matches_ = 0;
};

}  // namespace mbl
