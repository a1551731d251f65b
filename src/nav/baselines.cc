#include "nav/baselines.h"

#include <algorithm>
#include <cmath>

#include "nav/navigation_module.h"
#include "nav/progress_watch.h"
#include "perception/perception.h"

namespace mbl {
namespace {

class Baseline : public GoalModule {
 public:
  Baseline(std::string name, const RobotSpec& robot, const NavConfig& config, Rng& rng)
      : config_(config), rng_(rng), name_(std::move(name)), perception_(robot), progress_(config) {}

  const std::string& Name() const override { return name_; }
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return reason_; }
  void Abort() override {
    if (status_ == ModuleStatus::kRunning) {
      status_ = ModuleStatus::kFailed;
      reason_ = FailReason::kAborted;
    }
  }

  Command Tick(const SensorData& data) override {
    if (status_ != ModuleStatus::kRunning) return Command{};
    perception_.Update(data);
    state_.time = data.time;
    state_.odometry = data.odometry;
    UpdateEndGoal(state_, perception_, NavGoal{}, config_, data.camera.has_value());
    if (state_.end_goal_reached) {
      status_ = ModuleStatus::kSucceeded;
      return Command{};
    }
    Command cmd = state_.time - state_.goal_seen_time <= config_.goal_memory ? Home(data) : Steer(data);
    cmd.camera_pan = 0;
    reason_ = progress_.Check(data.time, data.odometry, cmd);
    if (reason_ != FailReason::kNone) status_ = ModuleStatus::kFailed;
    return cmd;
  }

 protected:
  virtual Command Steer(const SensorData& data) = 0;

  // PSD distance (m) by name; its maximum range when nothing is in range.
  double Psd(const SensorData& data, const std::string& name) const {
    const auto& psds = perception_.Spec().psds;
    for (size_t i = 0; i < psds.size() && i < data.psd.size(); ++i) {
      if (psds[i].name == name) return std::isfinite(data.psd[i].distance) ? data.psd[i].distance : psds[i].max_range;
    }
    return 2.0;
  }
  double Speed() const { return std::min(config_.cautious_speed, perception_.Spec().max_speed); }
  double TurnRate() const { return std::min(config_.cautious_turn, perception_.Spec().max_turn); }

  NavConfig config_;
  Rng& rng_;

 private:
  // Towards the goal last seen, slowing when the way ahead is short.
  Command Home(const SensorData& data) {
    const double bearing = WrapAngle(state_.goal_seen_bearing - state_.odometry.theta);
    Command cmd;
    cmd.omega = std::clamp(3.0 * bearing, -TurnRate(), TurnRate());
    if (std::abs(bearing) < DegToRad(20) && Psd(data, "PSD_FRONT") > 0.2) cmd.v = Speed();
    return cmd;
  }

  std::string name_;
  Perception perception_;
  ProgressWatch progress_;
  NavState state_;
  ModuleStatus status_ = ModuleStatus::kRunning;
  FailReason reason_ = FailReason::kNone;
};

class WallFollower final : public Baseline {
 public:
  using Baseline::Baseline;

 protected:
  Command Steer(const SensorData& data) override {
    const double front = Psd(data, "PSD_FRONT");
    const double right = Psd(data, "PSD_RIGHT");
    constexpr double kWall = 0.15;  // m, wanted distance from the right wall's surface
    Command cmd;
    if (front < 0.22) {
      cmd.omega = TurnRate();  // blocked: turn left on the spot
    } else if (right > 0.45) {
      cmd.v = 0.6 * Speed();  // lost the wall: curve right to find it again
      cmd.omega = -0.6 * TurnRate();
    } else {
      cmd.v = Speed();
      cmd.omega = std::clamp(4.0 * (kWall - right), -TurnRate(), TurnRate()) * 0.5;
    }
    return cmd;
  }
};

class RandomWalk final : public Baseline {
 public:
  using Baseline::Baseline;

 protected:
  Command Steer(const SensorData& data) override {
    Command cmd;
    if (turning_) {
      const double error = WrapAngle(target_ - data.odometry.theta);
      if (std::abs(error) < DegToRad(5)) {
        turning_ = false;
      } else {
        cmd.omega = std::clamp(4.0 * error, -TurnRate(), TurnRate());
        return cmd;
      }
    }
    const double clearance =
        std::min({Psd(data, "PSD_FRONT"), Psd(data, "PSD_LEFT") + 0.1, Psd(data, "PSD_RIGHT") + 0.1});
    if (clearance < 0.22 || data.time >= next_turn_) {
      const double sign = rng_.Uniform01() < 0.5 ? -1.0 : 1.0;
      target_ = WrapAngle(data.odometry.theta + sign * DegToRad(45 + 135 * rng_.Uniform01()));
      turning_ = true;
      next_turn_ = data.time + 5 + 10 * rng_.Uniform01();
      return cmd;
    }
    cmd.v = Speed();
    return cmd;
  }

 private:
  bool turning_ = false;
  double target_ = 0;
  double next_turn_ = 5;
};

}  // namespace

std::unique_ptr<GoalModule> MakeBaseline(const std::string& name, const RobotSpec& robot, const NavConfig& config,
                                         Rng& rng) {
  if (name == "wall-follower") return std::make_unique<WallFollower>(name, robot, config, rng);
  if (name == "random-walk") return std::make_unique<RandomWalk>(name, robot, config, rng);
  return nullptr;
}

}  // namespace mbl
