#include "run/runner.h"

#include <chrono>
#include <utility>

namespace mbl {

const char* StatusName(ModuleStatus status) {
  switch (status) {
    case ModuleStatus::kRunning: return "running";
    case ModuleStatus::kSucceeded: return "succeeded";
    case ModuleStatus::kFailed: return "failed";
  }
  return "?";
}

const char* ReasonName(FailReason reason) {
  switch (reason) {
    case FailReason::kNone: return "";
    case FailReason::kStuck: return "stuck";
    case FailReason::kTimedOut: return "timed_out";
    case FailReason::kAborted: return "aborted";
    case FailReason::kOther: return "other";
  }
  return "?";
}

Runner::Runner(Robot& robot, GoalModule& module, double speed)
    : robot_(robot),
      module_(module),
      pacer_(speed),
      data_(robot.Sense()),
      truth_(robot.Truth()),
      fault_(robot.Fault()) {
  if (fault_) {
    module_.Abort();
    finished_ = true;
  }
}

void Runner::Capture(const Command& command) {
  record::Frame& f = frame_;
  const SensorData& data = data_;
  f.index = ticks_;
  f.time = data.time;
  if (truth_) {  // as sensed: acting does not move the robot
    f.true_pose = truth_->pose;
    f.objects = truth_->objects;
  }
  f.odometry = data.odometry;
  f.belief = module_.Belief().value_or(data.odometry);
  f.psd = data.psd;
  f.camera_pan = data.camera_pan;
  f.ticks_left = data.ticks_left;
  f.ticks_right = data.ticks_right;
  f.camera_pixels = {};
  if (data.camera) {
    const CameraFrame& c = *data.camera;
    f.camera =
        record::FrameCamera{c.time, c.index, c.pan, c.tilt, c.image.width, c.image.height, c.noise, c.view, c.objects};
    f.camera_pixels = {c.image.width, c.image.height, 3, c.image.rgb.data()};
    f.camera_render = c.render;
  } else {
    f.camera.reset();
    f.camera_render.reset();
  }
  f.edge_pixels = {};
  f.module = module_.Name();
  module_.Describe(f);
  if (f.camera) f.camera->edges = !f.edge_pixels.empty();
  f.command = command;
  f.status = StatusName(module_.Status());
  f.reason = module_.ReasonText();
}

bool Runner::Step() {
  if (finished_) return false;
  const Command command = module_.Tick(data_);
  robot_.Act(command);
  if (!observers_.empty()) {
    Capture(command);
    for (const FrameObserver& observe : observers_) observe(frame_);
  }
  ++ticks_;
  if (module_.Status() != ModuleStatus::kRunning) {
    finished_ = true;
  } else {
    pacer_.WaitUntil(data_.time);
    robot_.Recycle(std::move(data_));
    data_ = robot_.Sense();
    if (auto fault = robot_.Fault()) {
      fault_ = std::move(fault);
      module_.Abort();
      finished_ = true;
    }
    if (auto truth = robot_.Truth()) {
      if (truth_) path_length_ += Norm(truth->pose.Position() - truth_->pose.Position());
      truth_ = std::move(truth);  // (the objects' poses: no copy each tick)
    }
  }
  return !finished_;
}

RunSummary Runner::Run() {
  const auto start = std::chrono::steady_clock::now();
  while (Step()) {}
  wall_time_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Summary();
}

RunSummary Runner::Summary() const {
  RunSummary s;
  s.status = module_.Status();
  s.reason = module_.Reason();
  s.reason_text = module_.ReasonText();
  if (fault_) {
    s.status = ModuleStatus::kFailed;
    s.reason = FailReason::kAborted;
    s.reason_text = fault_->reason;
  }
  s.sim_time = data_.time;
  s.wall_time = wall_time_;
  s.ticks = ticks_;
  s.path_length = path_length_;
  if (truth_) {
    s.collisions = truth_->collisions;
    const Pose2& truth = truth_->pose;
    const auto error = [&](const Pose2& p) { return Norm(p.Position() - truth.Position()); };
    s.odometry_error = error(data_.odometry);
    s.belief_error = error(module_.Belief().value_or(data_.odometry));
  }
  return s;
}

}  // namespace mbl
