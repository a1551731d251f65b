#include "sim/camera.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "robot/camera_model.h"

namespace mbl {
namespace {

Rgb Shade(Rgb c, double k) {
  auto ch = [k](uint8_t v) { return static_cast<uint8_t>(std::clamp(v * k + 0.5, 0.0, 255.0)); };
  return {ch(c[0]), ch(c[1]), ch(c[2])};
}

// Faces lit from one fixed direction: a face's brightness tells its orientation.
double FaceLight(Vec2 normal) {
  constexpr double kLx = 0.6, kLy = 0.8;
  return 0.5 + 0.4 * (0.5 + 0.5 * (normal.x * kLx + normal.y * kLy));
}

}  // namespace

CameraView ViewFromRobot(const CameraSpec& camera, Pose2 robot, double pan, double tilt) {
  return {robot.ToWorld({camera.position.x, camera.position.y}), camera.position.z, robot.theta + pan, tilt};
}

CameraRenderer::CameraRenderer(const CameraSpec& spec)
    : width_(spec.width),
      height_(spec.height),
      f_(CameraModel::FocalLength(spec)),
      cx_(0.5 * spec.width),
      cy_(0.5 * spec.height) {}

void CameraRenderer::SetLighting(double amplitude, double spacing) {
  light_amplitude_ = spacing > 0 ? std::clamp(amplitude, 0.0, 1.0) : 0;
  light_per_m_ = spacing > 0 ? 1 / spacing : 0;
  // Half of each axis's share of the light, in 1/256: the two shares sum to 256 * Light.
  light_table_.resize(kLightTable);
  for (size_t i = 0; i < kLightTable; ++i) {
    const double sn = std::sin(kPi * (static_cast<double>(i) + 0.5) / kLightTable);
    light_table_[i] = static_cast<uint32_t>(std::lround(128 * (1 - light_amplitude_ * sn * sn)));
  }
}

uint32_t CameraRenderer::LightAt(double x, double y) const {
  // sin²(pi x / spacing) from a table over one spacing: a floor pixel costs no trigonometry.
  const auto index = [&](double v) {
    const double turns = v * light_per_m_;
    return static_cast<size_t>(static_cast<int64_t>(std::floor((turns - std::floor(turns)) * kLightTable)) &
                               (kLightTable - 1));
  };
  return light_table_[index(x)] + light_table_[index(y)];
}

void CameraRenderer::Prepare(double tilt) {
  // Keep every pixel ray in front of the camera (see the header's limit).
  const double vhalf = std::atan(cy_ / f_);
  const double limit = 0.5 * kPi - vhalf - 1e-3;
  tilt = std::clamp(tilt, -limit, limit);
  if (prepared_ && tilt == tilt_) return;
  prepared_ = true;
  tilt_ = tilt;
  cos_tilt_ = std::cos(tilt);
  sin_tilt_ = std::sin(tilt);
  // Pixel ray in the camera's horizontal frame: (X, a, Z) with a = cx - u and
  // X = f cos(tilt) - b sin(tilt), Z = f sin(tilt) + b cos(tilt), b = cy - v.
  b_.resize(static_cast<size_t>(height_));
  for (int r = 0; r < height_; ++r) b_[r] = cy_ - (r + 0.5);
  auto X = [&](double b) { return f_ * cos_tilt_ - b * sin_tilt_; };
  auto Z = [&](double b) { return f_ * sin_tilt_ + b * cos_tilt_; };
  const double a_max = cx_ - 0.5;
  const double x_min = std::min(X(b_.front()), X(b_.back()));
  const double s_max = f_ * a_max / x_min;  // widest azimuth, at a corner
  s_lo_ = std::floor(-s_max);
  bins_ = static_cast<int>(std::ceil(s_max) - s_lo_);
  // Bin j's ray: (f, s) in the camera's horizontal frame, s at the bin centre, as a unit vector.
  bin_rays_.resize(static_cast<size_t>(bins_));
  for (int j = 0; j < bins_; ++j) {
    const double s = s_lo_ + j + 0.5;
    const double inv = 1.0 / std::hypot(f_, s);
    bin_rays_[static_cast<size_t>(j)] = {f_ * inv, s * inv};
  }
  const double z_top = Z(b_.front()), x_top = X(b_.front());
  max_slope_ = z_top > 0 ? z_top / x_top : z_top / std::hypot(x_top, a_max);
  runs_.clear();
  column_runs_.assign(static_cast<size_t>(width_) + 1, 0);
  for (int u = 0; u < width_; ++u) {
    column_runs_[u] = static_cast<int>(runs_.size());
    const double a = cx_ - (u + 0.5);
    for (int r = 0; r < height_; ++r) {
      const double s = f_ * a / X(b_[r]);
      const auto bin = static_cast<uint16_t>(std::clamp(static_cast<int>(std::floor(s - s_lo_)), 0, bins_ - 1));
      if (!runs_.empty() && runs_.back().bin == bin && static_cast<int>(runs_.size()) > column_runs_[u])
        ++runs_.back().r1;
      else
        runs_.push_back({static_cast<uint16_t>(r), static_cast<uint16_t>(r + 1), bin});
    }
  }
  column_runs_[width_] = static_cast<int>(runs_.size());
  faces_.resize(static_cast<size_t>(bins_) * kHits);
  face_count_.resize(static_cast<size_t>(bins_));
  // Where each row's pixels meet the floor, per unit camera height: t (X, a) with t = 1 / -Z.
  floor_along_.assign(static_cast<size_t>(height_), 0);
  floor_across_.assign(static_cast<size_t>(height_), 0);
  for (int r = 0; r < height_; ++r) {
    const double z = Z(b_[r]);
    if (z >= 0) continue;  // at or above the horizon: never the floor
    floor_along_[r] = X(b_[r]) / -z;
    floor_across_[r] = 1 / -z;
  }
  same_as_previous_.resize(static_cast<size_t>(bins_));
}

void CameraRenderer::Render(const RayCaster& caster, std::span<const WorldObject> objects, const CameraView& view,
                            Rgb floor, Image& out) {
  Prepare(view.tilt);
  const double h = view.height;
  const double cyaw = std::cos(view.yaw), syaw = std::sin(view.yaw);
  CastLimits lim;
  lim.eye_height = h;
  lim.max_slope = max_slope_;
  lim.max_hits = kHits;
  lim.max_distance = max_slope_ < 0 ? std::min(1e3, h / -max_slope_) : 1e3;  // all rays meet the floor by then
  std::array<RayHit, kMaxRayHits> hits;
  for (int j = 0; j < bins_; ++j) {
    const Vec2 ray = bin_rays_[static_cast<size_t>(j)];
    const Vec2 d{cyaw * ray.x - syaw * ray.y, syaw * ray.x + cyaw * ray.y};
    const int n = caster.Cast(view.position, d, lim, objects, hits);
    Face* faces = &faces_[static_cast<size_t>(j) * kHits];
    for (int k = 0; k < n; ++k) {
      const RayHit& hit = hits[k];
      Face& fc = faces[k];
      // Planes in the camera's horizontal frame, normals pointing away from the camera.
      const Vec2 m{-hit.n_in.x, -hit.n_in.y};
      fc.mx = cyaw * m.x + syaw * m.y;
      fc.my = -syaw * m.x + cyaw * m.y;
      fc.d = std::max(0.0, hit.t_in * Dot(m, d));
      fc.ox = cyaw * hit.n_out.x + syaw * hit.n_out.y;
      fc.oy = -syaw * hit.n_out.x + cyaw * hit.n_out.y;
      fc.od = std::max(0.0, hit.t_out * Dot(hit.n_out, d));
      fc.height = hit.height;
      const Vec2 at = view.position + hit.t_in * d;
      const double light = light_amplitude_ > 0 ? LightAt(at.x, at.y) / 256.0 : 1.0;
      fc.face = Shade(hit.colour, light * FaceLight(hit.n_in));
      fc.top = light == 1 ? hit.colour : Shade(hit.colour, light);
    }
    face_count_[j] = static_cast<uint8_t>(n);
    // Bins whose rays cross the same flat faces classify their pixels alike: one run for both.
    bool same = j > 0 && face_count_[j - 1] == n;
    for (int k = 0; same && k < n; ++k) {
      const RayHit& p = previous_[k];
      same = !p.object && !hits[k].object && p.index == hits[k].index && p.n_in == hits[k].n_in &&
             p.n_out == hits[k].n_out;
    }
    same_as_previous_[j] = same;
    std::copy_n(hits.begin(), n, previous_.begin());
  }

  out.width = width_;
  out.height = height_;
  out.rgb.resize(static_cast<size_t>(width_) * height_ * 3);
  uint8_t* const px = out.rgb.data();
  const double fcos = f_ * cos_tilt_, fs = f_ * sin_tilt_;
  const size_t stride = static_cast<size_t>(width_) * 3;
  // A pixel ray (X(b), a, Z(b)) meets the vertical plane m.q = d at height
  // z = h + d Z / (m . (X, a)); since m . (X, a) > 0, z >= z0 <=> g(b) = g0 + g1 b <= 0 with
  // g0 = (z0 - h)(mx f cos + my a) - d f sin, g1 = -(z0 - h) mx sin - d cos.
  // Rows r of [lo, hi) where g0 + g1 b_r > 0. As b_r falls with r, they are the top part of the
  // range when g1 > 0 and the bottom part when g1 < 0; found from the crossing row and checked
  // at the boundary, so the result is exactly the per-pixel test.
  auto where = [&](double g0, double g1, int lo, int hi) -> std::pair<int, int> {
    auto holds = [&](int r) { return g0 + g1 * b_[r] > 0; };
    if (lo >= hi || g1 == 0) return {lo, lo < hi && holds(lo) ? hi : lo};
    const double x = std::clamp(cy_ - 0.5 + g0 / g1, lo - 1.0, hi + 1.0);
    int k = std::clamp(static_cast<int>(std::ceil(x)), lo, hi);
    if (g1 > 0) {
      while (k > lo && !holds(k - 1)) --k;
      while (k < hi && holds(k)) ++k;
      return {lo, k};
    }
    while (k < hi && !holds(k)) ++k;
    while (k > lo && holds(k - 1)) --k;
    return {k, hi};
  };
  for (int u = 0; u < width_; ++u) {
    const double a = cx_ - (u + 0.5);
    uint8_t* col = px + static_cast<size_t>(u) * 3;
    const bool last = u + 1 == width_;
    auto fill = [&](std::pair<int, int> rows, const Rgb& c) {
      uint8_t* p = col + static_cast<size_t>(rows.first) * stride;
      if (!last) {  // one 4-byte store; its 4th byte is the next column's, written after this one
        const uint8_t quad[4] = {c[0], c[1], c[2], 0};
        for (int r = rows.first; r < rows.second; ++r, p += stride) std::memcpy(p, quad, 4);
        return;
      }
      for (int r = rows.first; r < rows.second; ++r, p += stride) std::memcpy(p, c.data(), 3);
    };
    // The floor, in even light one colour; in uneven light each pixel in the light of its floor point.
    const double ax = -syaw * a * h, ay = cyaw * a * h;
    auto fill_floor = [&](std::pair<int, int> rows) {
      if (light_amplitude_ <= 0) return fill(rows, floor);
      uint8_t* p = col + static_cast<size_t>(rows.first) * stride;
      for (int r = rows.first; r < rows.second; ++r, p += stride) {
        const double along = h * floor_along_[r], across = floor_across_[r];
        const uint32_t k =
            LightAt(view.position.x + cyaw * along + ax * across, view.position.y + syaw * along + ay * across);
        for (int c = 0; c < 3; ++c) p[c] = static_cast<uint8_t>((floor[c] * k + 128) >> 8);
      }
    };
    for (int ri = column_runs_[u]; ri < column_runs_[u + 1]; ++ri) {
      Run run = runs_[ri];
      while (ri + 1 < column_runs_[u + 1] && std::abs(runs_[ri + 1].bin - run.bin) == 1 &&
             same_as_previous_[std::max(runs_[ri + 1].bin, run.bin)]) {
        run.r1 = runs_[++ri].r1;  // the bins' rays cross the same faces
      }
      const Face* faces = &faces_[static_cast<size_t>(run.bin) * kHits];
      const int n = face_count_[run.bin];
      // Undecided rows: always one interval, as every outcome takes one end of it.
      int lo = run.r0, hi = run.r1;
      auto take = [&](std::pair<int, int> rows, const Rgb& c) {
        if (rows.first == rows.second) return;
        fill(rows, c);
        (rows.first == lo ? lo : hi) = rows.first == lo ? rows.second : rows.first;
      };
      auto take_floor = [&](std::pair<int, int> rows) {
        if (rows.first == rows.second) return;
        fill_floor(rows);
        (rows.first == lo ? lo : hi) = rows.first == lo ? rows.second : rows.first;
      };
      for (int k = 0; k < n && lo < hi; ++k) {
        const Face& fc = faces[k];
        const double w_in = fc.mx * fcos + fc.my * a;
        const double dz = fc.height - h;
        // Reaches the floor before this obstacle (z < 0 at its face).
        take_floor(where(-h * w_in - fc.d * fs, h * fc.mx * sin_tilt_ - fc.d * cos_tilt_, lo, hi));
        // Meets the face below its top.
        take(where(dz * w_in - fc.d * fs, -dz * fc.mx * sin_tilt_ - fc.d * cos_tilt_, lo, hi), fc.face);
        // Comes down onto its top (only a camera above it can).
        if (dz < 0)
          take(where(dz * (fc.ox * fcos + fc.oy * a) - fc.od * fs, -dz * fc.ox * sin_tilt_ - fc.od * cos_tilt_, lo, hi),
               fc.top);
        // The rest pass over it.
      }
      // Past every obstacle: sky above the horizon, floor below.
      const auto sky = where(fs, cos_tilt_, lo, hi);
      fill(sky, kSkyColour);
      fill_floor({sky.second, hi});
    }
  }
}

}  // namespace mbl
