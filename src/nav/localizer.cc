#include "nav/localizer.h"

#include <algorithm>
#include <cmath>

namespace mbl {
namespace {

constexpr int32_t kFreshMm = 60;      // as the explorer's grid: points sensed within this much motion
constexpr int32_t kMaxRangeMm = 900;  // farther, a floor boundary is off by several centimetres
constexpr int kMinPoints = 8;         // fewer points on known surfaces: no correction
constexpr int kIterations = 3;        // re-associating each time
constexpr float kMatureHits = 30;     // a cell keeps its first hits: later ones, seen from a belief
                                      // that has drifted since, would drag the surface along
constexpr float kMinHits = 4;         // hits a surface needs (a phantom edge is seen once or twice)
constexpr double kLine = 0.4;         // smaller / larger spread of the hits: along a line below this
// m, the surface's own uncertainty: a wall's thickness, its hits' noise, and the drift of the belief
// it was mapped from (which the matches cannot know: at 0.01 m they held the heading to the map
// and let the walls' directions correct it too little; docs/lab-notes.md)
constexpr double kSurfaceSigma = 0.05;
constexpr double kGate = 3;  // standard deviations: farther points are not on the surface
// The odometry's growth of uncertainty per metre driven and per radian turned: about twice
// what the realistic profile's wheels do (a heading error of ~1.5 % of the turning, docs/noise.md),
// so that matches may correct it.
constexpr double kShiftPerMetre = 0.03;
constexpr double kTurnPerRadian = 0.02;
constexpr double kTurnPerMetre = DegToRad(2);
constexpr double kMaxShiftSigma = 0.08;        // m: no more uncertain than this (a match this far off is
constexpr double kMaxTurnSigma = DegToRad(4);  // ... more likely the wrong wall than drift)
// The belief is never surer than this (m^2, m^2, rad^2): keeps the equations well conditioned.
constexpr double kMinVariance[3] = {1e-6, 1e-6, 1e-6};
// Straight runs of the camera's boundary points (Manhattan constraint): at least this many points
// in neighbouring bins, each within kSegmentGap of the last, kSegmentLength long, spread across
// the line by at most kSegmentAcross (RMS); a run's direction is known as a fitted line's, plus
// kSegmentSigmaAngle (edges, blur).
constexpr size_t kSegmentPoints = 8;
constexpr double kSegmentGap = 0.04;
constexpr double kSegmentLength = 0.12;
constexpr double kSegmentAcross = 0.02;
constexpr double kSegmentSigma0 = 0.002;
constexpr double kSegmentSigmaAngle = DegToRad(0.25);
constexpr int kDirectionFrames = 30;          // frames with segments the walls' direction is learnt over
constexpr double kDirectionAgreement = 0.85;  // resultant of (cos 4a, sin 4a) per segment: rectilinear
constexpr double kAlignGate = DegToRad(10);   // a segment farther off every wall direction is not a wall
// Sensor standard deviations, a + b d^2 at range d: PSDs (Sharp GP2D-style), and the camera's
// floor boundary (a pixel row spans ~6.5 cm at 1 m on the EyeBot's 160 x 120 camera).
constexpr double kPsdSigma0 = 0.005, kPsdSigma2 = 0.02;
constexpr double kCameraSigma0 = 0.01, kCameraSigma2 = 0.04;

// Solves h x = g for a 3 x 3 symmetric positive definite h (Cholesky).
std::array<double, 3> Solve(const std::array<double, 9>& h, const std::array<double, 3>& g) {
  const double l00 = std::sqrt(h[0]);
  const double l10 = h[3] / l00, l20 = h[6] / l00;
  const double l11 = std::sqrt(h[4] - l10 * l10);
  const double l21 = (h[7] - l20 * l10) / l11;
  const double l22 = std::sqrt(h[8] - l20 * l20 - l21 * l21);
  const double y0 = g[0] / l00, y1 = (g[1] - l10 * y0) / l11, y2 = (g[2] - l20 * y0 - l21 * y1) / l22;
  const double x2 = y2 / l22, x1 = (y1 - l21 * x2) / l11, x0 = (y0 - l10 * x1 - l20 * x2) / l00;
  return {x0, x1, x2};
}

// The diagonal of h's inverse.
std::array<double, 3> InverseDiagonal(const std::array<double, 9>& h) {
  std::array<double, 3> d{};
  for (int k = 0; k < 3; ++k) {
    std::array<double, 3> e{};
    e[static_cast<size_t>(k)] = 1;
    d[static_cast<size_t>(k)] = Solve(h, e)[static_cast<size_t>(k)];
  }
  return d;
}

constexpr int kN = ExploreMap::kSize;  // the surface grid has the explorer's geometry
constexpr double kCell = ExploreMap::kCell;

}  // namespace

Localizer::Localizer() : index_(static_cast<size_t>(kN) * kN, -1) {}

Pose2 Localizer::Belief(const Pose2& odometry) const { return Compose(correction_, odometry); }

std::array<double, 3> Localizer::Sigma() const {
  return {std::sqrt(variance_[0]), std::sqrt(variance_[1]), std::sqrt(variance_[2])};
}

void Localizer::Predict(const Pose2& odometry) {
  if (!started_) {
    started_ = true;
    last_odometry_ = odometry;
    return;
  }
  const double ds = Norm(odometry.Position() - last_odometry_.Position());
  const double dtheta = std::abs(WrapAngle(odometry.theta - last_odometry_.theta));
  last_odometry_ = odometry;
  const double shift = kShiftPerMetre * ds, turn = kTurnPerRadian * dtheta + kTurnPerMetre * ds;
  variance_[0] = std::min(variance_[0] + shift * shift, kMaxShiftSigma * kMaxShiftSigma);
  variance_[1] = std::min(variance_[1] + shift * shift, kMaxShiftSigma * kMaxShiftSigma);
  variance_[2] = std::min(variance_[2] + turn * turn, kMaxTurnSigma * kMaxTurnSigma);
}

int Localizer::CellIndex(Vec2 world) {
  if (!(std::abs(world.x) < kN * kCell && std::abs(world.y) < kN * kCell)) return -1;  // (and NaN)
  const auto i = ExploreMap::Index(world);
  if (!i) return -1;
  const int x = *i % kN, y = *i / kN;  // (Surface reads the 3 x 3 cells around)
  return x < 1 || y < 1 || x >= kN - 1 || y >= kN - 1 ? -1 : *i;
}

void Localizer::Add(Vec2 world) {
  const int i = CellIndex(world);
  if (i < 0) return;
  int32_t& k = index_[static_cast<size_t>(i)];
  if (k < 0) {
    k = static_cast<int32_t>(cells_.size());
    cells_.emplace_back();
  }
  const Vec2 centre = ExploreMap::Centre(i);
  const auto dx = static_cast<float>(world.x - centre.x), dy = static_cast<float>(world.y - centre.y);
  Cell& c = cells_[static_cast<size_t>(k)];
  if (c.n >= kMatureHits) return;
  c.n += 1, c.sx += dx, c.sy += dy, c.sxx += dx * dx, c.sxy += dx * dy, c.syy += dy * dy;
}

bool Localizer::Surface(Vec2 world, Vec2& mean, Vec2& normal) const {
  const int i = CellIndex(world);
  if (i < 0) return false;
  // The moments of the 3 x 3 cells, relative to the centre cell's centre.
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int32_t k = index_[static_cast<size_t>(i + dy * kN + dx)];
      if (k < 0) continue;
      const Cell& c = cells_[static_cast<size_t>(k)];
      const double ox = dx * kCell, oy = dy * kCell;
      n += c.n;
      sx += c.sx + c.n * ox, sy += c.sy + c.n * oy;
      sxx += c.sxx + 2 * ox * c.sx + c.n * ox * ox;
      syy += c.syy + 2 * oy * c.sy + c.n * oy * oy;
      sxy += c.sxy + ox * c.sy + oy * c.sx + c.n * ox * oy;
    }
  }
  if (n < kMinHits) return false;
  const double mx = sx / n, my = sy / n;
  const double cxx = sxx / n - mx * mx, cyy = syy / n - my * my, cxy = sxy / n - mx * my;
  // Eigenvalues of the 2 x 2 covariance; the normal is the smaller one's eigenvector.
  const double half = 0.5 * (cxx + cyy), root = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
  const double small = half - root, large = half + root;
  if (large <= 0 || small > kLine * kLine * large) return false;
  const double angle = 0.5 * std::atan2(2 * cxy, cxx - cyy);  // of the larger eigenvector
  normal = {-std::sin(angle), std::cos(angle)};
  mean = ExploreMap::Centre(i) + Vec2{mx, my};
  return true;
}

void Localizer::FindSegments() {
  // Runs of camera points in neighbouring bins, each within kSegmentGap of the last, fitted with
  // a line; only runs that are long and straight enough.
  segments_.clear();
  size_t first = 0;
  for (size_t k = 1; k <= points_.size(); ++k) {
    const bool joins = k < points_.size() && points_[k].camera && points_[k - 1].camera &&
                       points_[k].bin == points_[k - 1].bin + 1 && Norm(points_[k].p - points_[k - 1].p) < kSegmentGap;
    if (joins) continue;
    const size_t n = k - first;
    if (n >= kSegmentPoints && points_[first].camera) {
      double mx = 0, my = 0;
      for (size_t i = first; i < k; ++i) mx += points_[i].p.x, my += points_[i].p.y;
      mx /= static_cast<double>(n), my /= static_cast<double>(n);
      double cxx = 0, cyy = 0, cxy = 0;
      for (size_t i = first; i < k; ++i) {
        const double dx = points_[i].p.x - mx, dy = points_[i].p.y - my;
        cxx += dx * dx, cyy += dy * dy, cxy += dx * dy;
      }
      const double half = 0.5 * (cxx + cyy), root = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
      const double length = Norm(points_[k - 1].p - points_[first].p);
      const double across = std::sqrt(std::max(half - root, 0.0) / static_cast<double>(n));  // RMS, m
      if (length >= kSegmentLength && across <= kSegmentAcross) {
        // The direction's uncertainty: a line fitted to n points spread `across` over `length`.
        const double sigma =
            (across + kSegmentSigma0) * std::sqrt(12.0 / static_cast<double>(n)) / length + kSegmentSigmaAngle;
        segments_.push_back({0.5 * std::atan2(2 * cxy, cxx - cyy), 1 / (sigma * sigma)});
      }
    }
    first = k;
  }
}

void Localizer::LearnDirection(double heading) {
  if (grid_direction_ || direction_frames_ >= kDirectionFrames || segments_.empty()) return;
  ++direction_frames_;
  for (const Segment& s : segments_) {
    const double a = 4 * (heading + s.angle);
    direction_c_ += std::cos(a), direction_s_ += std::sin(a), direction_weight_ += 1;
  }
  if (direction_frames_ < kDirectionFrames) return;
  // Settled only when the segments agree (modulo 90 degrees) closely.
  if (direction_weight_ > 0 && std::hypot(direction_c_, direction_s_) >= kDirectionAgreement * direction_weight_) {
    grid_direction_ = 0.25 * std::atan2(direction_s_, direction_c_);
  }
}

bool Localizer::Match(const Pose2& odometry, const SpatialMap& map) {
  points_.clear();
  const auto& sources = map.Sources();
  const auto& ages = map.AgeMm();
  const auto& ranges = map.RangeMm();
  for (int bin = 0; bin < kBins; ++bin) {
    if (!IsObstacle(sources[bin]) || ages[bin] > kFreshMm || ranges[bin] > kMaxRangeMm) continue;
    const double d = ranges[bin] / 1000.0;
    const bool camera = sources[bin] == Source::kCamera;
    const double sigma = camera ? kCameraSigma0 + kCameraSigma2 * d * d : kPsdSigma0 + kPsdSigma2 * d * d;
    points_.push_back({map.Point(bin), std::hypot(sigma, kSurfaceSigma), bin, camera});
  }
  FindSegments();
  const Pose2 predicted = Belief(odometry);
  LearnDirection(predicted.theta);
  Pose2 pose = predicted;
  bool corrected = false;
  std::array<double, 9> information{};  // of the last step taken: prior and measurements
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    std::array<double, 9> h{};
    std::array<double, 3> g{};
    const auto add = [&](const double(&j)[3], double r, double weight) {
      for (size_t a = 0; a < 3; ++a) {
        g[a] -= weight * j[a] * r;
        for (size_t b = 0; b < 3; ++b) h[a * 3 + b] += weight * j[a] * j[b];
      }
    };
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    int matched = 0;
    for (const Point& q : points_) {
      const Vec2 p = q.p;
      const Vec2 w{pose.x + c * p.x - s * p.y, pose.y + s * p.x + c * p.y};
      Vec2 mean, normal;
      if (!Surface(w, mean, normal)) continue;
      const double r = Dot(normal, w - mean);
      if (std::abs(r) > kGate * q.sigma) continue;
      ++matched;
      const double j[3] = {normal.x, normal.y, normal.x * (-s * p.x - c * p.y) + normal.y * (c * p.x - s * p.y)};
      add(j, r, 1 / (q.sigma * q.sigma));
    }
    int aligned = 0;
    if (grid_direction_) {
      for (const Segment& seg : segments_) {
        // The segment's direction in the world, off the nearest wall direction.
        const double off = WrapAngle(4 * (pose.theta + seg.angle - *grid_direction_)) / 4;
        if (std::abs(off) > kAlignGate) continue;
        ++aligned;
        add({0, 0, 1}, off, seg.weight);
      }
    }
    if (matched < kMinPoints && aligned == 0) break;
    // The prediction, with the odometry's uncertainty.
    const double off[3] = {pose.x - predicted.x, pose.y - predicted.y, WrapAngle(pose.theta - predicted.theta)};
    for (size_t a = 0; a < 3; ++a) {
      const double prior = 1 / std::max(variance_[a], kMinVariance[a]);
      h[a * 4] += prior;
      g[a] -= prior * off[a];
    }
    const auto step = Solve(h, g);
    if (!std::isfinite(step[0]) || !std::isfinite(step[1]) || !std::isfinite(step[2])) break;
    pose.x += step[0];
    pose.y += step[1];
    pose.theta = WrapAngle(pose.theta + step[2]);
    information = h;
    corrected = true;
  }
  if (corrected) {
    ++matches_;
    variance_ = InverseDiagonal(information);
    correction_.theta = WrapAngle(pose.theta - odometry.theta);
    const double c = std::cos(correction_.theta), s = std::sin(correction_.theta);
    correction_.x = pose.x - (c * odometry.x - s * odometry.y);
    correction_.y = pose.y - (s * odometry.x + c * odometry.y);
  }
  const Pose2 belief = Belief(odometry);
  for (const Point& q : points_) Add(belief.ToWorld(q.p));
  return corrected;
}

}  // namespace mbl
