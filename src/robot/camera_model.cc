#include "robot/camera_model.h"

#include <cmath>

namespace mbl {

CameraModel::CameraModel(const CameraSpec& spec, double pan, double tilt)
    : width_(spec.width),
      height_(spec.height),
      f_(FocalLength(spec)),
      cx_(0.5 * spec.width),
      cy_(0.5 * spec.height),
      origin_(spec.position),
      tilt_(tilt),
      cos_pan_(std::cos(pan)),
      sin_pan_(std::sin(pan)),
      cos_tilt_(std::cos(tilt)),
      sin_tilt_(std::sin(tilt)) {}

double CameraModel::FocalLength(const CameraSpec& spec) { return 0.5 * spec.width / std::tan(0.5 * spec.hfov); }

Vec3 CameraModel::Ray(double u, double v) const {
  const Vec3 d = Direction(u, v);
  const double n = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  return {d.x / n, d.y / n, d.z / n};
}

Vec3 CameraModel::Direction(double u, double v) const {
  // Camera frame, then tilt about y (x towards z for positive tilt), then pan about z.
  const double cx = f_, cy = cx_ - u, cz = cy_ - v;
  const double x1 = cos_tilt_ * cx - sin_tilt_ * cz;
  const double z1 = sin_tilt_ * cx + cos_tilt_ * cz;
  return {cos_pan_ * x1 - sin_pan_ * cy, sin_pan_ * x1 + cos_pan_ * cy, z1};
}

std::optional<Vec2> CameraModel::Project(Vec3 p) const {
  const double dx = p.x - origin_.x, dy = p.y - origin_.y, dz = p.z - origin_.z;
  // Inverse pan, then inverse tilt.
  const double x1 = cos_pan_ * dx + sin_pan_ * dy;
  const double y1 = -sin_pan_ * dx + cos_pan_ * dy;
  const double cx = cos_tilt_ * x1 + sin_tilt_ * dz;
  const double cz = -sin_tilt_ * x1 + cos_tilt_ * dz;
  if (cx <= 1e-9) return std::nullopt;
  return Vec2{cx_ - f_ * y1 / cx, cy_ - f_ * cz / cx};
}

std::optional<Vec2> CameraModel::FloorPoint(double u, double v) const {
  const Vec3 d = Direction(u, v);  // unnormalised: the floor is where z reaches 0 either way
  if (d.z >= -1e-9 * f_) return std::nullopt;
  const double s = -origin_.z / d.z;
  return Vec2{origin_.x + s * d.x, origin_.y + s * d.y};
}

double CameraModel::HorizonRow() const { return cy_ + f_ * std::tan(tilt_); }

double CameraModel::FloorRow(double distance) const {
  return cy_ + f_ * std::tan(tilt_ + std::atan2(origin_.z, distance));
}

}  // namespace mbl
