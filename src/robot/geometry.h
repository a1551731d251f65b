#pragma once
// Plane geometry shared by every module: SI units (metres, radians), angles anticlockwise from +x.
#include <array>
#include <cmath>
#include <numbers>

namespace mbl {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
inline constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

/// Wraps an angle into [-pi, pi).
inline double WrapAngle(double a) {
  // Most angles are in range already: fmod(s, 2 pi) is s exactly then, so skipping the library
  // call gives the same bits (the monitors wrap hundreds of heading differences a tick).
  const double s = a + kPi;
  if (s >= 0 && s < 2.0 * kPi) return s - kPi;
  a = std::fmod(s, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a - kPi;
}

/// A direction in degrees, any finite value, as radians: within [-180, 180] exactly DegToRad
/// (the same bits as ever), beyond it wrapped into [-pi, pi). The degrees are reduced first:
/// fmod is exact, and the radians of a huge angle (1e308) would overflow the physics' floats.
inline double WrapDegrees(double deg) {
  if (deg >= -180.0 && deg <= 180.0) return DegToRad(deg);
  return WrapAngle(DegToRad(std::fmod(deg, 360.0)));
}

namespace detail {
// atan(k / 64), k = 0..64.
inline const std::array<double, 65>& AtanTable() {
  static const std::array<double, 65> table = [] {
    std::array<double, 65> t{};
    for (size_t k = 0; k < t.size(); ++k) t[k] = std::atan(static_cast<double>(k) / 64.0);
    return t;
  }();
  return table;
}
}  // namespace detail

/// atan2(y, x) to within 1e-15 rad (a few ulp), inlined: the map calls it for every bin of every
/// update and libm's is a slow library call. |y| / |x| or its inverse is z in [0, 1]; atan(z) =
/// atan(c) + atan(u) with c = k / 64 the nearest table point and u = (z - c) / (1 + z c),
/// |u| <= 1/128, whose odd series to u^9 is exact in double precision. Non-finite input goes to
/// std::atan2.
inline double FastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (!(ax < INFINITY && ay < INFINITY) || (ax == 0 && ay == 0)) return std::atan2(y, x);
  const bool steep = ay > ax;
  const double z = steep ? ax / ay : ay / ax;
  const auto k = static_cast<size_t>(z * 64.0 + 0.5);  // NOLINT(bugprone-incorrect-roundings): z >= 0
  const double c = static_cast<double>(k) / 64.0;
  const double u = (z - c) / (1.0 + z * c), u2 = u * u;
  double a = detail::AtanTable()[k] + u * (1.0 + u2 * (-1.0 / 3 + u2 * (1.0 / 5 + u2 * (-1.0 / 7 + u2 / 9))));
  if (steep) a = std::numbers::pi / 2 - a;
  if (std::signbit(x)) a = std::numbers::pi - a;
  return std::signbit(y) ? -a : a;
}

struct Vec2 {
  double x = 0;  ///< m
  double y = 0;  ///< m
  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend bool operator==(Vec2, Vec2) = default;
};
inline double Dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double Cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
// (Not std::hypot: a library call, guarding against overflow no distance here comes near; the
// monitors, driver and explorer take millions of norms a run.)
inline double Norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

struct Vec3 {
  double x = 0;  ///< m
  double y = 0;  ///< m
  double z = 0;  ///< m
  friend bool operator==(Vec3, Vec3) = default;
};

/// A pose in the plane: position and heading.
struct Pose2 {
  double x = 0;      ///< m
  double y = 0;      ///< m
  double theta = 0;  ///< rad, anticlockwise from +x
  Vec2 Position() const { return {x, y}; }
  /// Maps a point given in this pose's frame into the parent frame.
  Vec2 ToWorld(Vec2 local) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * local.x - s * local.y, y + s * local.x + c * local.y};
  }
  /// Maps a point of the parent frame into this pose's frame.
  Vec2 ToLocal(Vec2 world) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = world.x - x, dy = world.y - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  friend bool operator==(Pose2, Pose2) = default;
};

/// The pose `local`, given in `frame`'s frame, in the parent frame.
inline Pose2 Compose(const Pose2& frame, const Pose2& local) {
  const Vec2 p = frame.ToWorld(local.Position());
  return {p.x, p.y, WrapAngle(frame.theta + local.theta)};
}

}  // namespace mbl
