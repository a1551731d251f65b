#include "sim/sim_robot.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "robot/camera_model.h"

namespace mbl {
namespace {

int64_t StepsPer(double period, double step) { return std::max<int64_t>(1, std::llround(period / step)); }

}  // namespace

SimRobot::SimRobot(const WorldModel& model, const SimRobotOptions& options)
    : options_(options), sim_(model, options.seed, options.physics, options.start) {
  Init();
}

SimRobot::SimRobot(const WorldModel& model, const SimRobotOptions& options, Rng& rng)
    : options_(options), sim_(model, rng, options.physics, options.start) {
  Init();
}

void SimRobot::Init() {
  const RobotSpec& spec = Spec();
  const double dt = sim_.StepSize();
  control_steps_ = StepsPer(options_.control_period, dt);
  psd_steps_ = StepsPer(options_.psd_noise.period > 0 ? options_.psd_noise.period : 1.0 / options_.psd_rate, dt);
  if (spec.camera) {
    pan_ = pan_target_ = spec.camera->pan;
    tilt_ = spec.camera->tilt;
    camera_steps_ = StepsPer(1.0 / spec.camera->frame_rate, dt);
    latency_steps_ = std::clamp<int64_t>(std::llround(options_.camera_latency / dt), 0, camera_steps_ - 1);
    if (options_.render_camera) {
      renderer_.emplace(*spec.camera);
      renderer_->SetLighting(options_.camera_noise.lighting, options_.camera_noise.light_spacing);
    }
    CameraNoiseModel noise(options_.camera_noise, spec.camera->width, spec.camera->height,
                           CameraModel::FocalLength(*spec.camera));
    if (noise.Active()) camera_noise_.emplace(std::move(noise));
  }
  psd_.resize(spec.psds.size());
  for (const PsdSpec& psd : spec.psds) psd_dirs_.push_back({std::cos(psd.angle), std::sin(psd.angle)});
  odometry_ = sim_.RobotPose();
  odometry_.theta = WrapAngle(odometry_.theta);
  FireSensors();
}

SensorData SimRobot::Sense() {
  if (sensed_)
    for (int64_t k = 0; k < control_steps_; ++k) Advance();
  sensed_ = true;
  SensorData data;
  data.time = sim_.Time();
  data.psd = psd_;
  data.camera = std::move(frame_);
  frame_.reset();
  data.camera_pan = pan_;
  data.odometry = odometry_;
  data.ticks_left = ticks_left_;
  data.ticks_right = ticks_right_;
  return data;
}

void SimRobot::Act(const Command& command) {
  sim_.SetDrive(command.v, command.omega);
  const auto& cam = Spec().camera;
  if (command.camera_pan && cam && cam->pan_servo) {
    const double target = std::clamp(*command.camera_pan, cam->pan_min, cam->pan_max);
    // A hobby servo settles within its deadband of each new target, not on it.
    if (target != pan_target_ && options_.camera_noise.pan_error > 0)
      pan_error_ = options_.camera_noise.pan_error * Gaussian(sim_.Random());
    pan_target_ = target;
  }
}

void SimRobot::Advance() {
  const double heading_before = sim_.RobotPose().theta, pan_before = pan_;
  sim_.Step();
  const RobotSpec& spec = Spec();
  const double dt = sim_.StepSize();
  if (spec.camera && spec.camera->pan_servo) {
    const double slew = spec.camera->pan_speed * dt;
    pan_ += std::clamp(pan_target_ - pan_, -slew, slew);
  }
  camera_turn_rate_ = (WrapAngle(sim_.RobotPose().theta - heading_before) + (pan_ - pan_before)) / dt;
  // Odometry from the tick counts alone.
  const int64_t left = sim_.TicksLeft(), right = sim_.TicksRight();
  if (left != ticks_left_ || right != ticks_right_) {
    const double per_tick = kPi * spec.wheel.diameter / spec.wheel.ticks_per_rev;
    const double dl = static_cast<double>(left - ticks_left_) * per_tick;
    const double dr = static_cast<double>(right - ticks_right_) * per_tick;
    const double ds = 0.5 * (dl + dr), dtheta = (dr - dl) / spec.wheel.base;
    const double mid = odometry_.theta + 0.5 * dtheta;
    odometry_.x += ds * std::cos(mid);
    odometry_.y += ds * std::sin(mid);
    odometry_.theta = WrapAngle(odometry_.theta + dtheta);
    ticks_left_ = left;
    ticks_right_ = right;
  }
  FireSensors();
}

void SimRobot::FireSensors() {
  const int64_t n = sim_.Steps();
  if (n % psd_steps_ == 0) MeasurePsds();
  if (in_flight_ && n == in_flight_->arrival_step) DeliverFrame();
  if (renderer_ && n % camera_steps_ == 0) TakeFrame();
}

void SimRobot::MeasurePsds() {
  const RobotSpec& spec = Spec();
  const Pose2 pose = sim_.RobotPose();
  const double t = sim_.Time();
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (size_t k = 0; k < spec.psds.size(); ++k) {
    const PsdSpec& psd = spec.psds[k];
    const Vec2 origin{pose.x + c * psd.position.x - s * psd.position.y,
                      pose.y + s * psd.position.x + c * psd.position.y};
    const Vec2 dir{c * psd_dirs_[k].x - s * psd_dirs_[k].y, s * psd_dirs_[k].x + c * psd_dirs_[k].y};
    Vec2 normal{-dir.x, -dir.y};
    double d = sim_.Caster().Distance(origin, dir, psd.max_range, psd.position.z, sim_.Objects(), &normal);
    if (options_.psd_noise != PsdNoise{}) {
      const double incidence = std::acos(std::clamp(-Dot(dir, normal), -1.0, 1.0));
      d = NoisyPsd(d, psd.min_range, psd.max_range, options_.psd_noise, sim_.Random(), incidence);
    }
    psd_[k] = {t, std::max(d, psd.min_range)};
  }
}

void SimRobot::Recycle(SensorData&& data) {
  if (data.camera) spare_rgb_ = std::move(data.camera->image.rgb);
}

void SimRobot::TakeFrame() {
  const CameraSpec& cam = *Spec().camera;
  CameraFrame frame;
  frame.image.rgb = std::move(spare_rgb_);  // (Render overwrites every pixel)
  spare_rgb_.clear();
  frame.time = sim_.Time();
  frame.index = frame_index_++;
  frame.pan = pan_;
  frame.tilt = tilt_;
  const CameraView view = ViewFromRobot(cam, sim_.RobotPose(), pan_ + pan_error_, tilt_);
  frame.view = view;
  frame.objects.reserve(sim_.Objects().size());
  for (const WorldObject& o : sim_.Objects()) frame.objects.push_back(o.pose);
  const CameraNoiseModel::Draws noise =
      camera_noise_ ? camera_noise_->Draw(sim_.Random(), camera_turn_rate_) : CameraNoiseModel::Draws{};
  if (latency_steps_ == 0) {
    Render(sim_.Objects(), view, noise, frame);
    frame_ = std::move(frame);
    return;
  }
  const auto& objects = sim_.Objects();
  in_flight_ = InFlight{std::move(frame), view, {objects.begin(), objects.end()}, sim_.Steps() + latency_steps_, noise};
  if (options_.render_in_background) render_job_.Start([this] { RenderInFlight(); });
}

void SimRobot::Render(std::span<const WorldObject> objects, const CameraView& view,
                      const CameraNoiseModel::Draws& noise, CameraFrame& frame) {
  if (!camera_noise_) {
    renderer_->Render(sim_.Caster(), objects, view, sim_.Model().floor_colour, frame.image);
    return;
  }
  // The render kept beside the noisy image (for recordings), in a buffer handed back by its
  // last holder: a recorder's queue holds a few, and a fresh buffer costs zeroing and page faults.
  std::shared_ptr<Image> render = renders_.Take();
  renderer_->Render(sim_.Caster(), objects, view, sim_.Model().floor_colour, *render);
  camera_noise_->Apply(noise, *render, frame.image);
  frame.render = std::move(render);
  frame.noise = noise;
}

void SimRobot::RenderInFlight() {
  InFlight& f = *in_flight_;
  Render(f.objects, f.view, f.noise, f.frame);
}

void SimRobot::DeliverFrame() {
  if (options_.render_in_background) {
    render_job_.Wait();
  } else {
    RenderInFlight();
  }
  frame_ = std::move(in_flight_->frame);
  in_flight_.reset();
}

namespace {

struct Fnv {
  uint64_t h;
  void Bytes(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 0x100000001b3ull;
  }
  void Add(double v) { Add(std::bit_cast<uint64_t>(v)); }
  void Add(uint64_t v) { Bytes(&v, sizeof v); }
  void Add(int64_t v) { Add(static_cast<uint64_t>(v)); }
  void Add(int v) { Add(static_cast<int64_t>(v)); }
};

}  // namespace

uint64_t HashSensorData(const SensorData& data, uint64_t h) {
  Fnv f{h};
  f.Add(data.time);
  f.Add(static_cast<uint64_t>(data.psd.size()));
  for (const PsdReading& r : data.psd) {
    f.Add(r.time);
    f.Add(r.distance);
  }
  f.Add(static_cast<uint64_t>(data.camera.has_value()));
  if (data.camera) {
    f.Add(data.camera->time);
    f.Add(data.camera->index);
    f.Add(data.camera->pan);
    f.Add(data.camera->tilt);
    f.Add(data.camera->image.width);
    f.Add(data.camera->image.height);
    f.Bytes(data.camera->image.rgb.data(), data.camera->image.rgb.size());
  }
  f.Add(data.camera_pan);
  f.Add(data.odometry.x);
  f.Add(data.odometry.y);
  f.Add(data.odometry.theta);
  f.Add(data.ticks_left);
  f.Add(data.ticks_right);
  return f.h;
}

std::optional<GroundTruth> SimRobot::Truth() const {
  GroundTruth truth{TruePose(), sim_.Collisions().Total(), {}};
  truth.objects.reserve(sim_.Objects().size());
  for (const WorldObject& o : sim_.Objects()) truth.objects.push_back(o.pose);
  return truth;
}

}  // namespace mbl
