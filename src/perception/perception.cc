#include "perception/perception.h"

#include <cmath>
#include <span>

namespace mbl {
namespace {
MapConfig WithRadius(MapConfig map, const RobotSpec& spec) {
  map.robot_radius_mm = static_cast<int>(std::lround(spec.diameter * 500.0));
  return map;
}
}  // namespace

Perception::Perception(const RobotSpec& spec, PerceptionConfig config)
    : spec_(spec), map_(WithRadius(config.map, spec)), thread_(config.thread_spacing_mm), config_(config) {
  if (spec.camera) vision_.emplace(*spec.camera, config.vision);
  psd_.resize(spec.psds.size());
  psd_time_.assign(spec.psds.size(), -INFINITY);
  psd_lost_.assign(spec.psds.size(), 0);
  for (size_t i = 0; i < spec.psds.size(); ++i) {
    const PsdSpec& p = spec.psds[i];
    psd_[i] = {{p.position.x, p.position.y}, p.angle, INFINITY, p.max_range};
  }
}

Pose2 Perception::OdometryAt(double time) const {
  for (const Past& p : past_)
    if (p.time == time) return p.odometry;  // (frames are taken on control ticks)
  return odometry_;                         // older than the ring, or not on a tick: the best there is
}

void Perception::Update(const SensorData& data, const Pose2& pose) {
  odometry_ = pose;
  past_[past_next_] = {data.time, pose};
  past_next_ = (past_next_ + 1) % past_.size();
  std::span<const FloorRay> rays;
  if (vision_ && data.camera) {
    vision_->Process(*data.camera);
    rays = vision_->Rays();
    goal_ = vision_->Goal();
    const Pose2 then = data.camera->time == data.time ? odometry_ : OdometryAt(data.camera->time);
    if (then != odometry_) {
      const auto now = [&](Vec2 p) { return odometry_.ToLocal(then.ToWorld(p)); };
      rays_.assign(rays.begin(), rays.end());
      for (FloorRay& ray : rays_) ray.end = now(ray.end);
      rays = rays_;
      if (goal_.visible) {
        const Vec2 base = now(goal_.distance.value_or(1.0) * Vec2{std::cos(goal_.bearing), std::sin(goal_.bearing)});
        goal_.bearing = std::atan2(base.y, base.x);
        if (goal_.distance) goal_.distance = Norm(base);
      }
    }
  }
  const size_t n = std::min(psd_.size(), data.psd.size());
  psd_used_.clear();
  for (size_t i = 0; i < n; ++i) {
    const PsdReading& r = data.psd[i];
    const bool lost = !(r.distance <= psd_[i].max_range);
    if (r.time != psd_time_[i]) {  // a new reading (PSDs read slower than the control ticks)
      psd_time_[i] = r.time;
      psd_lost_[i] = lost ? psd_lost_[i] + 1 : 0;
    }
    if (lost && psd_lost_[i] < config_.psd_lost_to_clear) continue;
    psd_[i].distance = r.distance;
    psd_used_.push_back(psd_[i]);
  }
  map_.Update(pose, rays, psd_used_);
  thread_.Update(pose, map_.AnyInterest());
}

}  // namespace mbl
