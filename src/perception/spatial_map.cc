#include "perception/spatial_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mbl {
namespace {

constexpr int32_t kFar = std::numeric_limits<int32_t>::max();
constexpr double kDegPerRad = 180.0 / kPi;
constexpr int16_t kFar16 = std::numeric_limits<int16_t>::max();  // (accessibility is <= 30 m)

// Wrap for bins within one turn of 0..359 (no division; the loops over bins and runs stay in it).
int WrapNear(int bin) { return bin < 0 ? bin + kBins : bin >= kBins ? bin - kBins : bin; }
// Any bin to 0..359. Most are within a turn of 0 (atan2's bearings): two integer divisions
// cost more than the rest of BinOf.
int Wrap(int bin) { return bin >= -kBins && bin < 2 * kBins ? WrapNear(bin) : ((bin % kBins) + kBins) % kBins; }
// Inlined rounding and length (std::lround and std::hypot are library calls, and this runs for
// every column and bin of every update).
int32_t Round(double v) { return static_cast<int32_t>(std::floor(v + 0.5)); }
double Len(Vec2 v) { return std::sqrt(v.x * v.x + v.y * v.y); }
int32_t Mm(double metres) { return Round(metres * 1000.0); }

// The known-free limit of every bin: the least of known[b .. b + window) (known is padded so
// that the window needs no wrapping), less the robot's reach, at least 0. Window by window, each
// a pass over all bins; __restrict, as the loops vectorise only when the arrays cannot overlap.
void KnownFreeLimit(const int32_t* __restrict known, size_t window, int32_t reach, int32_t* __restrict least) {
  for (size_t b = 0; b < kBins; ++b) least[b] = known[b];
  for (size_t d = 1; d < window; ++d) {
    for (size_t b = 0; b < kBins; ++b) least[b] = std::min(least[b], known[b + d]);
  }
  for (size_t b = 0; b < kBins; ++b) least[b] = std::max(0, least[b] - reach);
}

// out[n] = min(out[n], row[n]) for whole blocks of 8 lanes (one 16-bit SIMD operation each).
void MinBlocks(const int16_t* __restrict row, int blocks, int16_t* __restrict out) {
  for (int n = 0; n < 8 * blocks; ++n) out[n] = std::min(out[n], row[n]);
}

// cos and sin of every whole degree.
struct Trig {
  std::array<double, kBins> cos{}, sin{};
  Trig() {
    for (size_t d = 0; d < kBins; ++d) {
      cos[d] = std::cos(DegToRad(static_cast<double>(d)));
      sin[d] = std::sin(DegToRad(static_cast<double>(d)));
    }
  }
};
const Trig& Deg() {
  static const Trig trig;
  return trig;
}

}  // namespace

const char* SourceName(Source source) {
  switch (source) {
    case Source::kNone: return "none";
    case Source::kCamera: return "camera";
    case Source::kPsd: return "psd";
    case Source::kCameraFree: return "camera_free";
    case Source::kPsdFree: return "psd_free";
  }
  return "?";
}

int BinOf(double bearing) {
  double degrees = RadToDeg(bearing);
  // Rounding to int is undefined past its range: a huge bearing is reduced first (fmod is
  // exact), a NaN one (never meant) goes to bin 0 rather than anywhere.
  if (!(std::fabs(degrees) < 1e9)) degrees = std::isfinite(degrees) ? std::fmod(degrees, 360.0) : 0.0;
  return Wrap(Round(degrees));
}
double BearingOf(int bin) { return WrapAngle(DegToRad(bin)); }
Vec2 BinDirection(int bin) {
  const auto b = static_cast<size_t>(bin);
  return {Deg().cos[b], Deg().sin[b]};
}

SpatialMap::SpatialMap(MapConfig config) : config_(config) {
  const double reach = config_.robot_radius_mm + config_.clearance_mm;
  const int steps = config_.awareness_mm / kLimitStepMm + 2;
  if (config_.awareness_mm < 1 || config_.awareness_mm > 30000 || config_.known_half_width_deg < 0 ||
      config_.known_half_width_deg > 90) {
    throw std::invalid_argument("map: awareness_mm must be 1..30000 and known_half_width_deg 0..90");
  }
  known_.assign(kBins + 2 * static_cast<size_t>(config_.known_half_width_deg), 0);
  limit_.assign(static_cast<size_t>(steps) * kLimitRow, kFar16);
  limit_width_.assign(static_cast<size_t>(steps), 90);
  const Trig& deg = Deg();
  for (int s = 0; s < steps; ++s) {
    const double d = s * kLimitStepMm;
    if (d > reach)
      limit_width_[static_cast<size_t>(s)] =
          static_cast<int16_t>(std::min(90, static_cast<int>(std::ceil(RadToDeg(std::asin(reach / d))))));
    for (size_t a = 0; a <= 90; ++a) {
      const double lateral = d * deg.sin[a];
      const double inside = reach * reach - lateral * lateral;
      if (inside > 0) {
        const auto limit = static_cast<int16_t>(std::max(0, static_cast<int32_t>(d * deg.cos[a] - std::sqrt(inside))));
        limit_[static_cast<size_t>(s) * kLimitRow + 90 + a] = limit;
        limit_[static_cast<size_t>(s) * kLimitRow + 90 - a] = limit;
      }
    }
  }
  Clear();
}

void SpatialMap::Clear() {
  source_.fill(Source::kNone);
  range_mm_.fill(kNothingMm);
  x_mm_.fill(0);
  y_mm_.fill(0);
  age_mm_.fill(0);
  Derive();
}

void SpatialMap::Update(const Pose2& odometry, std::span<const FloorRay> camera, std::span<const PsdRay> psd) {
  changed_ = false;
  Move(odometry);
  fresh_.fill(0);
  AddCamera(camera);
  AddPsd(psd);
  // Derive reads only the points: a robot standing still between camera frames (camera looks,
  // waiting for a frame) sees the same PSD echoes, so the derived bins stand too.
  if (changed_) Derive();
}

void SpatialMap::Set(int bin, double x_mm, double y_mm, Source source) {
  const auto b = static_cast<size_t>(bin);
  const int32_t x = Round(x_mm), y = Round(y_mm), range = Round(Len({x_mm, y_mm}));
  changed_ |= x != x_mm_[b] || y != y_mm_[b] || range != range_mm_[b] || source != source_[b] || age_mm_[b] != 0;
  x_mm_[b] = x;
  y_mm_[b] = y;
  range_mm_[b] = range;
  source_[b] = source;
  age_mm_[b] = 0;
  fresh_[b] = 1;
}

// Neighbouring bins whose points lie on one surface: same kind and no large jump between them.
bool SpatialMap::Connected(size_t a, size_t b) const {
  if (source_[a] == Source::kNone || source_[b] == Source::kNone) return false;
  if (IsObstacle(source_[a]) != IsObstacle(source_[b])) return false;
  const int32_t near = std::min(range_mm_[a], range_mm_[b]);
  return std::abs(range_mm_[a] - range_mm_[b]) < std::max(config_.jump_mm, near * config_.jump_percent / 100);
}

// Re-expresses the memory in the new robot frame, p' = R(-dtheta) (p - t) with t the new
// position in the old frame, and resamples it at the bin centres: each segment between connected
// neighbours fills the bins whose centre rays cross it, the ends of each polyline (and isolated
// points) go to their nearest bin exactly; the nearest range wins a bin.
void SpatialMap::Move(const Pose2& odometry) {
  if (!pose_) {
    pose_ = odometry;
    return;
  }
  const Pose2 old = *pose_;
  pose_ = odometry;
  const Vec2 t = old.ToLocal(odometry.Position());
  const double dtheta = WrapAngle(odometry.theta - old.theta);
  if (t.x == 0 && t.y == 0 && dtheta == 0) return;
  changed_ = true;

  age_carry_ += 1000.0 * Norm(t) + std::abs(RadToDeg(dtheta)) * config_.turn_age_mm_per_deg;
  const auto add = static_cast<int32_t>(age_carry_);
  age_carry_ -= add;

  const Trig& deg = Deg();
  const double c = std::cos(dtheta), s = std::sin(dtheta);
  const double tx = 1000.0 * t.x, ty = 1000.0 * t.y;
  std::array<Vec2, kBins> p{};          // new positions, mm
  std::array<double, kBins> bearing{};  // new bearings, deg
  for (size_t i = 0; i < kBins; ++i) {
    if (source_[i] == Source::kNone) continue;
    const double px = x_mm_[i] - tx, py = y_mm_[i] - ty;
    p[i] = {c * px + s * py, -s * px + c * py};
    bearing[i] = kDegPerRad * FastAtan2(p[i].y, p[i].x);  // (RadToDeg divides)
  }
  scratch_source_.fill(Source::kNone);
  scratch_range_.fill(kFar);
  // An end may replace a sample of its kind in the same bin (slack: it is the more exact point of
  // the same surface), else nearest wins.
  const auto put = [&](int bin, Vec2 q, int32_t age, Source source, bool end) {
    const auto b = static_cast<size_t>(WrapNear(bin));  // (bins within -270..270)
    double range = Len(q);
    if (age > config_.expiry_age_mm || range < 1.0) return;
    if (range >= config_.awareness_mm + 0.5) {  // (in whole mm)
      if (IsObstacle(source)) return;           // beyond the horizon
      q = (config_.awareness_mm / range) * q;   // known free up to the horizon
      range = config_.awareness_mm;
    }
    const auto r = Round(range);
    const bool same_kind = IsObstacle(scratch_source_[b]) == IsObstacle(source);
    const int32_t slack = end && same_kind ? std::max(config_.jump_mm, r * config_.jump_percent / 100) : 0;
    if (scratch_range_[b] != kFar && r >= scratch_range_[b] + slack) return;
    scratch_x_[b] = Round(q.x);
    scratch_y_[b] = Round(q.y);
    scratch_range_[b] = r;
    scratch_age_[b] = age;
    scratch_source_[b] = source;
  };
  std::array<bool, kBins> connected{};  // bin i to bin i + 1
  for (size_t i = 0; i < kBins; ++i) connected[i] = Connected(i, i + 1 == kBins ? 0 : i + 1);
  for (size_t i = 0; i < kBins; ++i) {
    const size_t next = i + 1 == kBins ? 0 : i + 1;
    if (!connected[i]) continue;
    double span = bearing[next] - bearing[i];  // wrapped into [-180, 180] (bearings are in it)
    if (span > 180) span -= 360;
    if (span < -180) span += 360;
    if (std::abs(span) > 90) continue;  // the robot is (nearly) on the segment
    const double lo = std::min(bearing[i], bearing[i] + span), hi = std::max(bearing[i], bearing[i] + span);
    const Vec2 a = p[i], e = p[next] - p[i];
    const int32_t age = std::max(age_mm_[i], age_mm_[next]) + add;
    const Source source = range_mm_[i] <= range_mm_[next] ? source_[i] : source_[next];
    // (The epsilon keeps a bin whose centre is exactly on an endpoint in one of the two segments.)
    const auto k0 = static_cast<int>(std::ceil(lo - 1e-6)), k1 = static_cast<int>(std::floor(hi + 1e-6));
    for (int k = k0; k <= k1; ++k) {
      const auto kb = static_cast<size_t>(WrapNear(k));
      const Vec2 d{deg.cos[kb], deg.sin[kb]};
      const double den = Cross(d, e);
      const double along = std::abs(den) < 1e-9 ? 0.0 : std::clamp(Cross(a, d) / den, 0.0, 1.0);
      put(k, a + along * e, age, source, false);
    }
  }
  for (size_t i = 0; i < kBins; ++i) {
    if (source_[i] == Source::kNone) continue;
    if (connected[i] && connected[i == 0 ? kBins - 1 : i - 1]) continue;
    put(Round(bearing[i]), p[i], age_mm_[i] + add, source_[i], true);
  }
  for (size_t b = 0; b < kBins; ++b) {
    source_[b] = scratch_source_[b];
    const bool none = source_[b] == Source::kNone;
    x_mm_[b] = none ? 0 : scratch_x_[b];
    y_mm_[b] = none ? 0 : scratch_y_[b];
    range_mm_[b] = none ? kNothingMm : scratch_range_[b];
    age_mm_[b] = none ? 0 : scratch_age_[b];
  }
}

// The camera's view replaces what memory held in the bins it covers, except remembered obstacles
// nearer than the floor the camera can see there (its blind zone); several columns per bin: the
// nearest wins. An obstacle beyond the horizon only says the floor is free up to it.
void SpatialMap::AddCamera(std::span<const FloorRay> rays) {
  if (rays.empty()) return;
  scratch_range_.fill(kFar);
  scratch_source_.fill(Source::kNone);
  Bins<int32_t>& near = scratch_age_;  // per bin: nearest floor seen, mm
  near.fill(kFar);
  for (const FloorRay& ray : rays) {
    Vec2 q = 1000.0 * ray.end;
    const double r = Len(q);
    if (r < 1.0) continue;
    const bool obstacle = ray.obstacle && r < config_.awareness_mm + 0.5;
    if (r >= config_.awareness_mm + 0.5) q = (config_.awareness_mm / r) * q;
    const auto range = Round(Len(q));
    const auto b = static_cast<size_t>(BinOf(FastAtan2(q.y, q.x)));
    near[b] = std::min(near[b], Mm(ray.near));
    if (range >= scratch_range_[b]) continue;
    scratch_range_[b] = range;
    scratch_x_[b] = Round(q.x);
    scratch_y_[b] = Round(q.y);
    scratch_source_[b] = obstacle ? Source::kCamera : Source::kCameraFree;
  }
  for (int b = 0; b < kBins; ++b) {
    const auto ub = static_cast<size_t>(b);
    if (scratch_source_[ub] == Source::kNone) continue;
    if (IsObstacle(source_[ub]) && range_mm_[ub] < near[ub]) continue;  // in the blind zone
    Set(b, scratch_x_[ub], scratch_y_[ub], scratch_source_[ub]);
  }
}

// PSDs are precise at any range, so a hit overrides the camera in its bin unless the camera saw
// an obstacle clearly nearer (something the beam passes over). "Nothing in range" only fills bins
// the camera did not just see.
void SpatialMap::AddPsd(std::span<const PsdRay> rays) {
  for (const PsdRay& ray : rays) {
    bool hit = std::isfinite(ray.distance) && ray.distance <= ray.max_range;
    const double d = hit ? ray.distance : ray.max_range;
    Vec2 end = 1000.0 * (ray.origin + d * Vec2{std::cos(ray.angle), std::sin(ray.angle)});
    const double range = Len(end);
    if (range < 1.0) continue;
    if (range >= config_.awareness_mm + 0.5) {
      hit = false;
      end = (config_.awareness_mm / range) * end;
    }
    const int bin = BinOf(FastAtan2(end.y, end.x));
    const auto ub = static_cast<size_t>(bin);
    if (fresh_[ub]) {
      if (!hit) continue;
      const auto r = static_cast<int32_t>(range);
      if (IsObstacle(source_[ub]) && range_mm_[ub] < r - std::max(50, r * 15 / 100)) continue;
    }
    Set(bin, end.x, end.y, hit ? Source::kPsd : Source::kPsdFree);
  }
}

void SpatialMap::Derive() {
  const int k = config_.known_half_width_deg;
  const double reach = config_.robot_radius_mm + config_.clearance_mm;
  const int32_t stale = config_.stale_age_mm;
  for (size_t b = 0; b < kBins; ++b) {  // (| rather than ||: no branch, so it vectorises)
    const int none = source_[b] == Source::kNone, stale_age = age_mm_[b] > stale;
    unknown_[b] = static_cast<uint8_t>(none | stale_age);
  }
  // Known-free limit: the bin and its neighbours must be known that far, less the robot's reach.
  // (known_ holds k bins of padding either side, so the window needs no wrapping.)
  const auto uk = static_cast<size_t>(k);
  int32_t* known = known_.data();
  for (size_t b = 0; b < kBins; ++b) known[b + uk] = range_mm_[b] * (1 - unknown_[b]);  // 0 if unknown
  for (size_t n = 0; n < uk; ++n) {
    known[n] = known[n + kBins];            // bins k before 0: 360 - k ..
    known[uk + kBins + n] = known[uk + n];  // bins past 359: 0 ..
  }
  KnownFreeLimit(known, 2 * uk + 1, static_cast<int32_t>(reach), accessible_mm_.data());
  // Obstacles: the robot's disc (radius + clearance) moving along bin b stops where it would
  // touch the obstacle point, i.e. at d cos(delta) - sqrt(reach^2 - (d sin(delta))^2), read from
  // the table built in the constructor.
  const int max_step = static_cast<int>(limit_width_.size()) - 1;
  reach_.fill(kFar16);
  for (size_t b = 0; b < kBins; ++b) reach_[b + 90] = static_cast<int16_t>(accessible_mm_[b]);
  for (int j = 0; j < kBins; ++j) {
    const auto uj = static_cast<size_t>(j);
    if (!IsObstacle(source_[uj])) continue;
    const int s = std::min(range_mm_[uj] / kLimitStepMm, max_step);
    const int w = limit_width_[static_cast<size_t>(s)];
    const int16_t* row = &limit_[static_cast<size_t>(s) * kLimitRow + 90 - static_cast<size_t>(w)];
    int16_t* out = &reach_[uj + 90 - static_cast<size_t>(w)];
    MinBlocks(row, (2 * w + 1 + 7) / 8, out);
  }
  for (size_t b = 0; b < kBins; ++b) {
    int16_t acc = reach_[b + 90];
    if (b < 90) acc = std::min(acc, reach_[b + 90 + kBins]);           // from bins past 359
    if (b >= kBins - 90) acc = std::min(acc, reach_[b + 90 - kBins]);  // from bins before 0
    accessible_mm_[b] = acc;
  }
  // Areas of interest: accessible bins just past a large jump from a near obstacle to something
  // farther (the far side is where a new corridor may open).
  interest_mm_.fill(0);
  for (int i = 0; i < kBins; ++i) {
    const int j = WrapNear(i + 1);
    const auto ui = static_cast<size_t>(i), uj = static_cast<size_t>(j);
    if (unknown_[ui] || unknown_[uj]) continue;
    const bool i_near = range_mm_[ui] < range_mm_[uj];
    const auto near_bin = i_near ? ui : uj;
    const int far_bin = i_near ? j : i, dir = i_near ? 1 : -1;
    const int32_t near = range_mm_[near_bin], far = range_mm_[i_near ? uj : ui];
    if (!IsObstacle(source_[near_bin])) continue;
    if (far - near < std::max(config_.jump_mm, near * config_.jump_percent / 100)) continue;
    const int width = std::max(1, static_cast<int>(std::ceil(RadToDeg(std::atan2(config_.interest_width_mm, near)))));
    for (int n = 0; n < width; ++n) {
      const auto b = static_cast<size_t>(WrapNear(far_bin + dir * n));
      if (unknown_[b]) break;
      const int32_t acc = accessible_mm_[b];
      if (acc >= config_.min_interest_mm) interest_mm_[b] = std::max(interest_mm_[b], std::min(acc, near));
    }
  }
  FindInterestAreas();
}

int32_t SpatialMap::BoundaryMm(int bin) const {
  const auto b = static_cast<size_t>(Wrap(bin));
  return IsObstacle(source_[b]) ? range_mm_[b] : kNothingMm;
}

Vec2 SpatialMap::Point(int bin) const {
  const auto b = static_cast<size_t>(Wrap(bin));
  return {x_mm_[b] / 1000.0, y_mm_[b] / 1000.0};
}

template <typename F>
void SpatialMap::ForSector(Sector sector, F&& f) const {
  const int from = BinOf(sector.from);
  const int count = Wrap(BinOf(sector.to) - from) + 1;
  for (int n = 0; n < count; ++n) f(static_cast<size_t>(WrapNear(from + n)));
}

SectorAccess SpatialMap::Access(Sector sector) const {
  SectorAccess out{std::numeric_limits<double>::infinity(), 0, 0};
  const double bin_width = DegToRad(1);
  ForSector(sector, [&](size_t b) {
    const double d = accessible_mm_[b] / 1000.0;
    out.min = std::min(out.min, d);
    out.max = std::max(out.max, d);
    out.area += 0.5 * d * d * bin_width;
  });
  return out;
}

double SpatialMap::UnknownFraction(Sector sector) const {
  int total = 0, unknown = 0;
  ForSector(sector, [&](size_t b) {
    ++total;
    unknown += unknown_[b];
  });
  return total ? static_cast<double>(unknown) / total : 0.0;
}

namespace {
// Calls f(first, length) for each circular run of bins where pred(bin) holds.
template <typename P, typename F>
void ForRuns(P&& pred, F&& f) {
  int start = 0;
  while (start < kBins && pred(start)) ++start;
  if (start == kBins) {
    f(0, kBins);
    return;
  }
  for (int n = 1; n <= kBins; ++n) {
    const int b = WrapNear(start + n);
    if (!pred(b)) continue;
    int len = 0;
    while (len < kBins && pred(WrapNear(b + len))) ++len;
    f(b, len);
    n += len;
  }
}
}  // namespace

void SpatialMap::FindInterestAreas() {
  interest_by_side_.fill(std::nullopt);
  ForRuns([&](int b) { return interest_mm_[static_cast<size_t>(b)] > 0; },
          [&](int first, int len) {
            const int centre = WrapNear(first + len / 2);
            AreaOfInterest area;
            area.bearing = WrapAngle(DegToRad(first + 0.5 * (len - 1)));
            area.size = len;
            area.distance = interest_mm_[static_cast<size_t>(centre)] / 1000.0;
            area.side = SideOf(area.bearing, config_.ahead_half_width);
            area.first_bin = first;
            auto& best = interest_by_side_[static_cast<size_t>(area.side)];
            if (!best || area.size > best->size) best = area;
          });
}

std::optional<AreaOfInterest> SpatialMap::Interest(Side side) const {
  return interest_by_side_[static_cast<size_t>(side)];
}

bool SpatialMap::AnyInterest() const {
  return std::any_of(interest_mm_.begin(), interest_mm_.end(), [](int32_t v) { return v > 0; });
}

size_t SpatialMap::UnknownSectors(std::span<Sector> out) const {
  size_t n = 0;
  ForRuns([&](int b) { return unknown_[static_cast<size_t>(b)] != 0; },
          [&](int first, int len) {
            if (n < out.size()) out[n++] = {DegToRad(first - 0.5), DegToRad(first + len - 0.5)};
          });
  return n;
}

bool SpatialMap::IsAccessible(Vec2 point) const {
  const double r = 1000.0 * Norm(point);
  if (r < 1.0) return true;
  return r <= accessible_mm_[static_cast<size_t>(BinOf(FastAtan2(point.y, point.x)))];
}

bool SpatialMap::WayClear(Vec2 point, double radius) const {
  const double px = 1000.0 * point.x, py = 1000.0 * point.y, r = 1000.0 * radius;
  const double length2 = px * px + py * py;
  for (size_t b = 0; b < kBins; ++b) {
    if (!IsObstacle(source_[b])) continue;
    const double qx = x_mm_[b], qy = y_mm_[b];
    const double t = length2 > 0 ? std::clamp((qx * px + qy * py) / length2, 0.0, 1.0) : 0.0;
    const double dx = qx - t * px, dy = qy - t * py;
    if (dx * dx + dy * dy < r * r) return false;
  }
  return true;
}

std::optional<Vec2> SpatialMap::NearestAccessiblePoint(double bearing, double min_distance) const {
  const int b0 = BinOf(bearing);
  const int32_t need = std::max<int32_t>(1, Mm(min_distance));
  for (int k = 0; k <= kBins / 2; ++k) {
    for (int b : {b0 + k, b0 - k}) {
      const auto ub = static_cast<size_t>(Wrap(b));
      if (accessible_mm_[ub] < need) continue;
      const double d = accessible_mm_[ub] / 1000.0, a = DegToRad(Wrap(b));
      return Vec2{d * std::cos(a), d * std::sin(a)};
    }
  }
  return std::nullopt;
}

}  // namespace mbl
