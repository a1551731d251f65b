#pragma once
// SpatialMap: the radial, robot-centred map of dissertation 2.4.1. 360 one-degree bins; bin i is
// the direction i degrees anticlockwise from the robot's heading (bin 0 ahead, 90 left, 270
// right) and covers [i - 0.5, i + 0.5) degrees. Everything is fixed arrays of 360 integers
// (millimetres, motion-age millimetres); an update allocates nothing.
//
// Each bin holds at most one point (robot frame, mm): either an obstacle's boundary (seen by the
// camera or a PSD) or the end of known free floor (the camera saw floor, or a PSD saw nothing, up
// to there). Points are kept while they leave the sensors' view and moved with the odometry: the
// remembered boundary is a polyline through neighbouring bins (broken at large discontinuities)
// that is turned and shifted into the new robot frame and resampled where the bin centre rays
// cross it, while the ends of each polyline keep their exact positions; so neither turning nor
// driving opens holes, loses extent or drifts. Points age with the motion and are dropped once too
// old or beyond the awareness horizon. Derived per bin: accessibility, areas of interest, unknown.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "perception/vision.h"
#include "robot/geometry.h"

namespace mbl {

inline constexpr int kBins = 360;
template <typename T>
using Bins = std::array<T, kBins>;

/// "Nothing sensed in this bin": the value of RangeMm / BoundaryMm then.
inline constexpr int32_t kNothingMm = -1;

/// What a bin's point is and which sensor gave it.
enum class Source : uint8_t {
  kNone = 0,        ///< nothing sensed (the range is kNothingMm)
  kCamera = 1,      ///< obstacle boundary from edge detection (white)
  kPsd = 2,         ///< obstacle boundary from a PSD (orange)
  kCameraFree = 3,  ///< the camera saw free floor up to the point
  kPsdFree = 4,     ///< a PSD saw nothing up to the point (its range or the horizon)
};
const char* SourceName(Source source);
inline bool IsObstacle(Source s) { return s == Source::kCamera || s == Source::kPsd; }

struct MapConfig {
  int awareness_mm = 2000;                 ///< mm, nothing beyond this is kept (the awareness horizon)
  int expiry_age_mm = 1500;                ///< mm of motion after which a remembered point is dropped
  int stale_age_mm = 700;                  ///< mm of motion after which a bin counts as unknown again
  int turn_age_mm_per_deg = 4;             ///< mm of age one degree of turning adds
  int robot_radius_mm = 93;                ///< mm
  int clearance_mm = 30;                   ///< mm kept between the robot's edge and any obstacle
  int jump_mm = 300;                       ///< mm, a boundary discontinuity is at least this ...
  int jump_percent = 30;                   ///< ... and this percentage of the nearer range
  int interest_width_mm = 200;             ///< mm, how far beside a discontinuity an area of interest spans
  int min_interest_mm = 200;               ///< mm, accessible distance an area of interest needs
  int known_half_width_deg = 2;            ///< bins either side that must be known to go along a bin
  double ahead_half_width = DegToRad(10);  ///< rad, "ahead" sector half width
};

/// A PSD measurement, in the robot frame.
struct PsdRay {
  Vec2 origin;             ///< m, sensor position
  double angle = 0;        ///< rad, beam direction, anticlockwise from the heading
  double distance = 0;     ///< m, +infinity (or above max_range) when nothing was in range
  double max_range = 2.0;  ///< m
};

/// Directions from `from` anticlockwise to `to` (rad, robot frame), e.g. {-0.26, 0.26} ahead.
struct Sector {
  double from = 0;  ///< rad
  double to = 0;    ///< rad
};

/// Accessibility within a sector.
struct SectorAccess {
  double min = 0;   ///< m, shortest accessible distance of any bin
  double max = 0;   ///< m, longest accessible distance of any bin
  double area = 0;  ///< m^2, accessible area (sum of the bins' circular sectors)
};

/// A contiguous run of area-of-interest bins.
struct AreaOfInterest {
  double bearing = 0;   ///< rad, centre of the run, anticlockwise from the heading
  double size = 0;      ///< deg, angular width of the run (number of bins)
  double distance = 0;  ///< m, accessible distance at the centre of the run
  Side side = Side::kAhead;
  int first_bin = 0;  ///< bins first_bin .. first_bin + size - 1 (mod 360)
};

/// Bin of a bearing (rad): round to the nearest degree, 0..359.
int BinOf(double bearing);
/// Bearing of a bin's centre, rad in [-pi, pi).
double BearingOf(int bin);
/// Unit vector along a bin's centre (robot frame), bin 0..359: from a table, no sin or cos.
Vec2 BinDirection(int bin);

class SpatialMap {
 public:
  /// Throws std::invalid_argument unless awareness_mm is 1..30000 and known_half_width_deg 0..90.
  explicit SpatialMap(MapConfig config = {});

  /// One perception step: moves the memory to the new odometry pose (the first call only sets
  /// it), then fuses the camera rays (empty when no new frame) and PSD readings, then derives
  /// accessibility, interest and unknown bins. Points are robot-frame metres.
  void Update(const Pose2& odometry, std::span<const FloorRay> camera, std::span<const PsdRay> psd);
  /// Forgets everything (keeps the pose).
  void Clear();

  const MapConfig& Config() const { return config_; }

  // Per-bin arrays (index = bin).
  const Bins<int32_t>& RangeMm() const { return range_mm_; }  ///< mm to the point, or kNothingMm
  const Bins<Source>& Sources() const { return source_; }
  const Bins<int32_t>& AgeMm() const { return age_mm_; }                ///< mm of motion since sensed
  const Bins<int32_t>& AccessibleMm() const { return accessible_mm_; }  ///< mm the centre can go (0 = none)
  const Bins<int32_t>& InterestMm() const { return interest_mm_; }      ///< mm to the area of interest, 0 = none
  const Bins<uint8_t>& UnknownBins() const { return unknown_; }         ///< 1 = must be sensed first

  /// mm to the obstacle boundary in a bin, or kNothingMm when no obstacle is known there.
  int32_t BoundaryMm(int bin) const;
  /// The bin's point (robot frame, m); meaningless when the bin holds nothing.
  Vec2 Point(int bin) const;

  // Queries for the navigation monitors (robot frame, SI units).
  SectorAccess Access(Sector sector) const;
  /// The largest area of interest whose centre is on that side.
  std::optional<AreaOfInterest> Interest(Side side) const;
  bool AnyInterest() const;
  /// Fraction (0..1) of the sector's bins that are unknown; > 0 means a red arc in it.
  double UnknownFraction(Sector sector) const;
  /// Contiguous unknown runs (for display); writes up to out.size(), returns how many.
  size_t UnknownSectors(std::span<Sector> out) const;
  /// True when the robot's centre can safely move to `point` (robot frame, m).
  bool IsAccessible(Vec2 point) const;
  /// True unless an obstacle point lies within `radius` (m) of the straight way from the robot's
  /// centre to `point` (robot frame, m): what a goal already set must keep. Looser than
  /// IsAccessible (no clearance, no need for known floor), so that noise at the edge of what
  /// is accessible does not cancel goals one after another.
  bool WayClear(Vec2 point, double radius) const;
  /// The point (robot frame, m) at the accessible distance along the bin nearest to `bearing`
  /// whose accessible distance is at least `min_distance`; nullopt when no bin qualifies.
  std::optional<Vec2> NearestAccessiblePoint(double bearing, double min_distance) const;

 private:
  void Move(const Pose2& odometry);
  void AddCamera(std::span<const FloorRay> rays);
  void AddPsd(std::span<const PsdRay> rays);
  void Derive();
  void Set(int bin, double x_mm, double y_mm, Source source);
  bool Connected(size_t a, size_t b) const;
  template <typename F>
  void ForSector(Sector sector, F&& f) const;

  MapConfig config_;
  std::optional<Pose2> pose_;
  double age_carry_ = 0;  // sub-millimetre motion not yet added to the ages
  bool changed_ = false;  // a point changed during this Update (else Derive's results stand)

  // State (range_mm_ caches |x, y|).
  Bins<int32_t> x_mm_{}, y_mm_{}, range_mm_{}, age_mm_{};
  Bins<Source> source_{};
  // Derived.
  Bins<int32_t> accessible_mm_{}, interest_mm_{};
  Bins<uint8_t> unknown_{};
  // Where the robot's disc, moving along a bin, touches an obstacle point d mm away a degrees
  // off that bin: limit_[s * kLimitRow + 90 + a], a = -90..90, for d = s * kLimitStepMm (rounded
  // down: conservative), and how many degrees either side an obstacle at that distance reaches.
  // Built once. reach_ is the accessibility with 90 bins of padding either side, so the loop over
  // offsets is contiguous (it vectorises); the padding folds back onto the bins afterwards.
  // Both are int16 (mm, awareness is at most 30 m) so SSE2's 8-lane pminsw does the loop. The
  // loop runs in whole blocks of 8 (no scalar tail), so rows and reach_ have room past the
  // window: entries beyond an obstacle's reach are kFar16 and change nothing.
  static constexpr int kLimitStepMm = 4;
  static constexpr size_t kLimitRow = 192;  // >= 90 - w + (2 w + 1 rounded up to 8), any w <= 90
  std::vector<int16_t> limit_;
  std::vector<int16_t> limit_width_;
  std::array<int16_t, kBins + 180 + 8> reach_{};
  std::vector<int32_t> known_;  // per bin with known_half_width_deg padding: range, 0 if unknown
  // The largest area of interest per Side, found once per Derive (monitors ask many times a tick).
  std::array<std::optional<AreaOfInterest>, 3> interest_by_side_{};
  void FindInterestAreas();
  // Scratch for one update.
  Bins<int32_t> scratch_x_{}, scratch_y_{}, scratch_range_{}, scratch_age_{};
  Bins<Source> scratch_source_{};
  Bins<uint8_t> fresh_{};
};

}  // namespace mbl
