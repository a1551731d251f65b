#include "sim/raycast.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mbl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vec2 Perp(Vec2 a) { return {-a.y, a.x}; }

// One slab of the slab test: narrows [t_in, t_out] to where the ray is within |coordinate| <= h.
bool Slab(double o, double d, double h, Vec2 axis, double& t_in, double& t_out, Vec2& n_in, Vec2& n_out) {
  if (std::abs(d) < 1e-12) return std::abs(o) <= h;
  const double inv = 1.0 / d;
  const double ta = (-h - o) * inv, tb = (h - o) * inv;
  const double near = d > 0 ? ta : tb, far = d > 0 ? tb : ta;
  const Vec2 n_near = d > 0 ? -1.0 * axis : axis;  // the face the ray enters by faces it
  if (near > t_in) {
    t_in = near;
    n_in = n_near;
  }
  if (far < t_out) {
    t_out = far;
    n_out = -1.0 * n_near;
  }
  return true;
}

bool HitRect(const Rect& r, Vec2 o, Vec2 d, RayHit& hit) {
  const Vec2 across = Perp(r.axis);
  const Vec2 rel = o - r.centre;
  double t_in = -kInf, t_out = kInf;
  if (!Slab(Dot(rel, r.axis), Dot(d, r.axis), r.half_length, r.axis, t_in, t_out, hit.n_in, hit.n_out)) return false;
  if (!Slab(Dot(rel, across), Dot(d, across), r.half_width, across, t_in, t_out, hit.n_in, hit.n_out)) return false;
  if (t_out < 0 || t_in > t_out) return false;
  if (t_in < 0) {  // starts inside
    t_in = 0;
    hit.n_in = -1.0 * d;
  }
  hit.t_in = t_in;
  hit.t_out = t_out;
  return true;
}

bool HitCircle(Vec2 c, double radius, Vec2 o, Vec2 d, RayHit& hit) {
  const Vec2 oc = o - c;
  const double b = Dot(oc, d);
  const double disc = b * b - (Dot(oc, oc) - radius * radius);
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  const double t_in = -b - s, t_out = -b + s;
  if (t_out < 0) return false;
  const double inv_r = 1.0 / radius;
  hit.t_out = t_out;
  hit.n_out = inv_r * (oc + t_out * d);
  if (t_in < 0) {
    hit.t_in = 0;
    hit.n_in = -1.0 * d;
  } else {
    hit.t_in = t_in;
    hit.n_in = inv_r * (oc + t_in * d);
  }
  return true;
}

bool HitObject(const WorldObject& obj, Vec2 o, Vec2 d, RayHit& hit) {
  return IsRound(obj.kind) ? HitCircle(obj.pose.Position(), obj.radius, o, d, hit) : HitRect(BoxRect(obj), o, d, hit);
}

// The hits found so far, sorted by entry distance. Holds more than kMaxRayHits so that hits found
// out of order (a wall seen from a later grid cell) are not lost before the nearer ones arrive.
class HitList {
 public:
  void Insert(const RayHit& h) {
    if (!h.object)
      for (int k = 0; k < n_; ++k)
        if (!hits_[k].object && hits_[k].index == h.index) return;  // a wall in several cells
    int k = kCap - 1;
    if (n_ < kCap)
      k = n_++;
    else if (hits_[k].t_in <= h.t_in)
      return;  // full, and farther than all of them
    while (k > 0 && hits_[k - 1].t_in > h.t_in) {
      hits_[k] = hits_[k - 1];
      --k;
    }
    hits_[k] = h;
  }
  // How many hits make the answer once every hit entering before `t_final` is known, or -1 when
  // more may still be needed. A ray sees past hit k only if it passed over hits 0..k, which takes
  // a slope of at least `pass`; the cast ends when no ray is that steep (blocked), or when such
  // rays are already above the tallest obstacle there is (`top`, m).
  int Complete(double t_final, const CastLimits& lim, double top) const {
    double pass = -kInf;
    for (int k = 0; k < n_ && hits_[k].t_in <= t_final; ++k) {
      const RayHit& h = hits_[k];
      const double rise = h.height - lim.eye_height;  // over its near face, or down onto its top
      pass = std::max(pass, rise / std::max(rise > 0 ? h.t_in : h.t_out, 1e-12));
      if (k + 1 >= lim.max_hits || pass >= lim.max_slope || (pass >= 0 && lim.eye_height + pass * h.t_out >= top))
        return k + 1;
    }
    return -1;
  }
  int Emit(int count, std::span<RayHit, kMaxRayHits> out) const {
    std::copy_n(hits_.begin(), count, out.begin());
    return count;
  }
  int Size() const { return n_; }
  static bool Blocks(const RayHit& h, const CastLimits& lim) {
    return h.height - lim.eye_height >= h.t_in * lim.max_slope;
  }

 private:
  static constexpr int kCap = 2 * kMaxRayHits;
  std::array<RayHit, kCap> hits_;
  int n_ = 0;
};

// Signed distance from p to a rectangle (negative inside).
double RectDistance(const Rect& r, Vec2 p) {
  const Vec2 rel = p - r.centre;
  const double qx = std::abs(Dot(rel, r.axis)) - r.half_length;
  const double qy = std::abs(Dot(rel, Perp(r.axis))) - r.half_width;
  const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0);
  return std::sqrt(ox * ox + oy * oy) + std::min(std::max(qx, qy), 0.0);
}

}  // namespace

Rect WallRect(const Wall& wall) {
  const Vec2 ab = wall.b - wall.a;
  const double len = Norm(ab);
  const double h = 0.5 * std::max(wall.thickness, kMinWallThickness);
  Rect r;
  r.centre = 0.5 * (wall.a + wall.b);
  r.axis = len > 1e-12 ? (1.0 / len) * ab : Vec2{1, 0};
  r.half_length = 0.5 * len + h;
  r.half_width = h;
  return r;
}

Rect BoxRect(const WorldObject& box) {
  return Rect{box.pose.Position(), {std::cos(box.pose.theta), std::sin(box.pose.theta)}, box.radius, box.radius};
}

RayCaster::RayCaster(const std::vector<Wall>& walls, double cell_size) {
  walls_.reserve(walls.size());
  Vec2 lo{kInf, kInf}, hi{-kInf, -kInf};
  std::vector<std::array<double, 4>> boxes;  // AABBs: min x, min y, max x, max y
  for (const Wall& w : walls) {
    const Rect r = WallRect(w);
    walls_.push_back({r, w.height, w.colour});
    max_wall_height_ = std::max(max_wall_height_, w.height);
    const Vec2 across = Perp(r.axis);
    const double ex = std::abs(r.axis.x) * r.half_length + std::abs(across.x) * r.half_width;
    const double ey = std::abs(r.axis.y) * r.half_length + std::abs(across.y) * r.half_width;
    boxes.push_back({r.centre.x - ex, r.centre.y - ey, r.centre.x + ex, r.centre.y + ey});
    lo = {std::min(lo.x, r.centre.x - ex), std::min(lo.y, r.centre.y - ey)};
    hi = {std::max(hi.x, r.centre.x + ex), std::max(hi.y, r.centre.y + ey)};
  }
  if (walls_.empty()) return;  // nx_ = 0: objects only
  const double w = hi.x - lo.x, h = hi.y - lo.y;
  // A maze cell is 0.18-0.36 m; a quarter metre keeps a few wall pieces per grid cell.
  cell_ = cell_size > 0 ? cell_size : 0.25;
  cell_ = std::max(cell_, std::sqrt(w * h / 262144.0));  // at most ~512 x 512 cells
  inv_cell_ = 1.0 / cell_;
  min_ = lo;
  nx_ = std::max(1, static_cast<int>(std::ceil(w * inv_cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(h * inv_cell_)));
  auto cell_range = [&](double a, double b, int n, double origin) {
    const int i0 = std::clamp(static_cast<int>(std::floor((a - origin) * inv_cell_)), 0, n - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((b - origin) * inv_cell_)), 0, n - 1);
    return std::pair{i0, i1};
  };
  std::vector<int> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 0; k < boxes.size(); ++k) {
      const auto [x0, x1] = cell_range(boxes[k][0], boxes[k][2], nx_, min_.x);
      const auto [y0, y1] = cell_range(boxes[k][1], boxes[k][3], ny_, min_.y);
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const size_t c = static_cast<size_t>(y) * nx_ + x;
          if (pass == 0)
            ++count[c + 1];
          else
            cell_walls_[count[c]++] = static_cast<int>(k);
        }
    }
    if (pass == 0) {
      for (size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
      cell_start_ = count;
      cell_walls_.resize(static_cast<size_t>(count.back()));
    }
  }
}

int RayCaster::Cast(Vec2 o, Vec2 d, const CastLimits& lim, std::span<const WorldObject> objects,
                    std::span<RayHit, kMaxRayHits> out) const {
  HitList list;
  RayHit hit;
  double top = max_wall_height_;
  for (size_t k = 0; k < objects.size(); ++k) {
    top = std::max(top, objects[k].height);
    if (!HitObject(objects[k], o, d, hit) || hit.t_in > lim.max_distance) continue;
    hit.height = objects[k].height;
    hit.colour = objects[k].colour;
    hit.index = static_cast<int>(k);
    hit.object = true;
    list.Insert(hit);
  }
  auto finish = [&] {
    const int n = list.Complete(kInf, lim, top);
    return list.Emit(n < 0 ? std::min(list.Size(), lim.max_hits) : n, out);
  };
  if (nx_ == 0) return finish();

  // Clip the ray to the grid, then walk its cells in order (Amanatides & Woo).
  double t0 = 0, t1 = lim.max_distance;
  const double gx[2] = {min_.x, min_.x + nx_ * cell_}, gy[2] = {min_.y, min_.y + ny_ * cell_};
  const double oo[2] = {o.x, o.y}, dd[2] = {d.x, d.y};
  for (int a = 0; a < 2; ++a) {
    const double* g = a == 0 ? gx : gy;
    if (std::abs(dd[a]) < 1e-12) {
      if (oo[a] < g[0] || oo[a] > g[1]) return finish();
      continue;
    }
    const double ta = (g[0] - oo[a]) / dd[a], tb = (g[1] - oo[a]) / dd[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  if (t0 > t1) return finish();
  int ix = std::clamp(static_cast<int>(std::floor((o.x + t0 * d.x - min_.x) * inv_cell_)), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor((o.y + t0 * d.y - min_.y) * inv_cell_)), 0, ny_ - 1);
  const int sx = d.x > 0 ? 1 : -1, sy = d.y > 0 ? 1 : -1;
  const double dtx = std::abs(d.x) > 1e-12 ? cell_ / std::abs(d.x) : kInf;
  const double dty = std::abs(d.y) > 1e-12 ? cell_ / std::abs(d.y) : kInf;
  double tmx = dtx < kInf ? (min_.x + (ix + (sx > 0)) * cell_ - o.x) / d.x : kInf;
  double tmy = dty < kInf ? (min_.y + (iy + (sy > 0)) * cell_ - o.y) / d.y : kInf;
  // A wall in the previous cell too was tested there (or before): same answer, skip it.
  const int* prev_begin = cell_walls_.data();
  const int* prev_end = prev_begin;
  while (true) {
    const size_t c = static_cast<size_t>(iy) * nx_ + ix;
    for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      if (std::find(prev_begin, prev_end, cell_walls_[k]) != prev_end) continue;
      const WallPrism& w = walls_[cell_walls_[k]];
      if (!HitRect(w.rect, o, d, hit) || hit.t_in > lim.max_distance) continue;
      hit.height = w.height;
      hit.colour = w.colour;
      hit.index = cell_walls_[k];
      hit.object = false;
      list.Insert(hit);
    }
    prev_begin = cell_walls_.data() + cell_start_[c];
    prev_end = cell_walls_.data() + cell_start_[c + 1];
    const double t_exit = std::min({tmx, tmy, t1});
    if (const int n = list.Complete(t_exit, lim, top); n >= 0) return list.Emit(n, out);
    if (t_exit >= t1) break;
    if (tmx < tmy) {
      ix += sx;
      tmx += dtx;
      if (ix < 0 || ix >= nx_) break;
    } else {
      iy += sy;
      tmy += dty;
      if (iy < 0 || iy >= ny_) break;
    }
  }
  return finish();
}

double RayCaster::Clearance(Vec2 p, double max_radius, std::span<const WorldObject> objects) const {
  double best = max_radius;
  for (const WorldObject& o : objects)
    best = std::min(best, IsRound(o.kind) ? Norm(p - o.pose.Position()) - o.radius : RectDistance(BoxRect(o), p));
  if (nx_ == 0) return best;
  auto cell = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) * inv_cell_)), 0, n - 1);
  };
  const int x0 = cell(p.x - max_radius, min_.x, nx_), x1 = cell(p.x + max_radius, min_.x, nx_);
  const int y0 = cell(p.y - max_radius, min_.y, ny_), y1 = cell(p.y + max_radius, min_.y, ny_);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const size_t c = static_cast<size_t>(y) * nx_ + x;
      for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k)
        best = std::min(best, RectDistance(walls_[cell_walls_[k]].rect, p));
    }
  return best;
}

double RayCaster::Distance(Vec2 origin, Vec2 dir, double max_distance, double beam_height,
                           std::span<const WorldObject> objects, Vec2* normal) const {
  CastLimits lim;
  lim.max_distance = max_distance;
  lim.eye_height = beam_height;
  lim.max_slope = 0;
  lim.max_hits = kMaxRayHits;
  std::array<RayHit, kMaxRayHits> hits;
  const int n = Cast(origin, dir, lim, objects, hits);
  for (int k = 0; k < n; ++k) {
    if (!HitList::Blocks(hits[k], lim)) continue;
    if (normal) *normal = hits[k].n_in;
    return hits[k].t_in;
  }
  return kInf;
}

}  // namespace mbl
