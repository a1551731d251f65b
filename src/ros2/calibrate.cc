#include "ros2/calibrate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <ostream>
#include <sstream>

#include "core/error.h"
#include "core/rule.h"
#include "sim/builtin_files.h"

namespace mbl::ros2 {

namespace {

constexpr int kSubSteps = 4;  // the model steps 4 times per tick (5 ms at 50 Hz, as the physics does)

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Displacement of each tick interval: along the heading (m) or of the heading (rad).
std::vector<double> MeasuredSteps(const std::vector<CalibrationSample>& s, bool turning) {
  std::vector<double> out;
  for (size_t i = 1; i < s.size(); ++i) {
    const Pose2& a = s[i - 1].odometry;
    const Pose2& b = s[i].odometry;
    out.push_back(turning ? std::remainder(b.theta - a.theta, 2 * kPi)
                          : (b.x - a.x) * std::cos(a.theta) + (b.y - a.y) * std::sin(a.theta));
  }
  return out;
}

class Sequence {
 public:
  Sequence(Robot& robot, const RobotSpec& spec, const CalibrateOptions& options, std::ostream& log)
      : robot_(robot), spec_(spec), options_(options), log_(log), data_(robot.Sense()), start_(data_.odometry) {}

  /// Holds `command` for `seconds` of robot time; returns every tick's sample (the first is the
  /// tick the command was first sent on).
  std::vector<CalibrationSample> Hold(const Command& command, double seconds) {
    std::vector<CalibrationSample> samples;
    const double end = data_.time + seconds;
    while (data_.time < end - 1e-9) {
      Check(command);
      samples.push_back({data_.time, command, data_.odometry, data_.psd});
      robot_.Act(command);
      if (data_.camera) latencies_.push_back(data_.time - data_.camera->time);
      robot_.Recycle(std::move(data_));
      data_ = robot_.Sense();
      if (const auto fault = robot_.Fault())
        throw InputError({"calibrate", 0, 0}, "the robot stopped: " + fault->message);
    }
    samples.push_back({data_.time, command, data_.odometry, data_.psd});
    return samples;
  }
  const SensorData& Data() const { return data_; }
  double CameraLatency() const { return Median(latencies_); }

 private:
  void Check(const Command& command) {
    const double moved = Norm(data_.odometry.Position() - start_.Position());
    if (moved > options_.area && command.v != 0) {
      Stop("the robot is " + FormatNumber(std::round(moved * 100) / 100) + " m from where it started (--area " +
           FormatNumber(options_.area) + ")");
    }
    for (size_t i = 0; i < data_.psd.size() && i < spec_.psds.size(); ++i) {
      const double d = data_.psd[i].distance;
      // Only a sensor the motion heads towards (a disc turning on the spot heads nowhere).
      const double a = spec_.psds[i].angle;
      const bool ahead = command.v > 0 ? std::cos(a) > 0.5 : command.v < 0 && std::cos(a) < -0.5;
      if (ahead && d < options_.min_distance) {
        Stop(spec_.psds[i].name + " reads " + FormatNumber(std::round(d * 1000) / 1000) + " m (--min-distance " +
             FormatNumber(options_.min_distance) + ")");
      }
    }
  }
  [[noreturn]] void Stop(const std::string& why) {
    robot_.Act({});
    log_ << "calibrate: stopped: " << why << "\n";
    throw InputError({"calibrate", 0, 0}, "stopped early: " + why + "; give it more room");
  }

  Robot& robot_;
  const RobotSpec& spec_;
  const CalibrateOptions& options_;
  std::ostream& log_;
  SensorData data_;
  Pose2 start_;
  std::vector<double> latencies_;
};

}  // namespace

std::vector<double> ModelSteps(const std::vector<CalibrationSample>& samples, bool turning, double accel, double lag,
                               double deadband, double half_base) {
  std::vector<double> out;
  double lagged = 0, set = 0;
  for (size_t i = 1; i < samples.size(); ++i) {
    const double dt = (samples[i].time - samples[i - 1].time) / kSubSteps;
    const double target = turning ? samples[i - 1].command.omega : samples[i - 1].command.v;
    double moved = 0;
    for (int k = 0; k < kSubSteps; ++k) {
      lagged += lag > 0 ? (1 - std::exp(-dt / lag)) * (target - lagged) : target - lagged;
      const double wheel = std::abs(turning ? lagged * half_base : lagged);
      const double command = wheel < deadband ? 0 : lagged;
      set += std::clamp(command - set, -accel * dt, accel * dt);
      moved += set * dt;
    }
    out.push_back(moved);
  }
  return out;
}

StepFit FitStep(const std::vector<CalibrationSample>& samples, bool turning) {
  const std::vector<double> measured = MeasuredSteps(samples, turning);
  StepFit best{0, 0, 1, std::numeric_limits<double>::infinity()};
  const auto fit = [&](double accel, double lag) {
    const std::vector<double> model = ModelSteps(samples, turning, accel, lag);
    double mm = 0, md = 0;
    for (size_t i = 0; i < model.size(); ++i) {
      mm += model[i] * model[i];
      md += model[i] * measured[i];
    }
    // Straight, the odometry's scale is measured against a wall instead (a free gain there
    // trades off against the lag); turning, the wheel base's error shows as one.
    const double gain = turning && mm > 0 ? std::clamp(md / mm, 0.5, 2.0) : 1.0;
    double e = 0;
    for (size_t i = 0; i < model.size(); ++i) e += (gain * model[i] - measured[i]) * (gain * model[i] - measured[i]);
    return StepFit{accel, lag, gain, std::sqrt(e / static_cast<double>(std::max<size_t>(1, model.size())))};
  };
  // A coarse grid (accel log-spaced, lag linear), then a finer one about its best.
  const double lo = turning ? 0.5 : 0.05, hi = turning ? 200 : 20;
  for (int i = 0; i <= 80; ++i) {
    const double accel = lo * std::pow(hi / lo, i / 80.0);
    for (int j = 0; j <= 60; ++j) {
      const double lag = 0.005 * j;
      if (const StepFit f = fit(accel, lag); f.rms < best.rms) best = f;
    }
  }
  const StepFit coarse = best;
  for (int i = -20; i <= 20; ++i) {
    const double accel = coarse.accel * std::pow(hi / lo, i / 1600.0);
    for (int j = -10; j <= 10; ++j) {
      const double lag = std::max(0.0, coarse.lag + 0.0005 * j);
      if (const StepFit f = fit(accel, lag); f.rms < best.rms) best = f;
    }
  }
  return best;
}

Calibration Calibrate(Robot& robot, const RobotSpec& spec, const CalibrateOptions& options, std::ostream& log) {
  Sequence seq(robot, spec, options, log);
  Calibration c;
  // Within the robot's limits, so the model is fitted to what was sent.
  const double speed = std::min(options.speed, spec.max_speed), turn = std::min(options.turn, spec.max_turn);
  const auto say = [&](const std::string& what) { log << "calibrate: " << what << "\n" << std::flush; };
  seq.Hold({}, 0.5);
  // Straight steps: forward from rest and back again, each fitted from its start to rest.
  say("forward and back at " + FormatNumber(speed) + " m/s");
  // A step: 1 s of `command` from rest, then 0.8 s of rest, as one response.
  const auto step = [&seq](const Command& command) {
    auto samples = seq.Hold(command, 1.0);
    const auto rest = seq.Hold({}, 0.8);
    samples.insert(samples.end(), rest.begin() + 1, rest.end());
    return samples;
  };
  const auto forward = step({speed, 0, {}});
  const auto back = step({-speed, 0, {}});
  say("turning left and right at " + FormatNumber(std::round(RadToDeg(turn))) + " deg/s");
  const auto left = step({0, turn, {}});
  const auto right = step({0, -turn, {}});
  const StepFit f = FitStep(forward, false), b = FitStep(back, false);
  const StepFit l = FitStep(left, true), r = FitStep(right, true);
  c.max_accel = 0.5 * (f.accel + b.accel);
  c.max_turn_accel = 0.5 * (l.accel + r.accel);
  // The lag shows best in the straight steps (the turns' is the same motors').
  c.motor_lag = 0.5 * (f.lag + b.lag);
  say("acceleration " + FormatNumber(std::round(c.max_accel * 100) / 100) + " m/s^2, turning " +
      FormatNumber(std::round(RadToDeg(c.max_turn_accel))) + " deg/s^2, lag " +
      FormatNumber(std::round(c.motor_lag * 1000)) + " ms");
  // Deadband: creep forward, faster each step, until the odometry moves.
  say("creeping forward to find the deadband");
  double still = 0;
  c.deadband = -1;
  for (double v = 0.0025; v <= 0.1 + 1e-9; v += 0.0025) {
    const auto creep = seq.Hold({v, 0, {}}, 0.3 + 4 * c.motor_lag);
    const Pose2 a = creep.front().odometry, z = creep.back().odometry;
    // Moving: at least half of what it would at this speed over the hold's second half.
    if (Norm(z.Position() - a.Position()) > 0.25 * v * (creep.back().time - creep.front().time)) {
      c.deadband = 0.5 * (still + v);
      break;
    }
    still = v;
  }
  seq.Hold({}, 0.5);
  if (c.deadband < 0) throw InputError({"calibrate", 0, 0}, "the robot did not move at up to 0.1 m/s");
  // Odometry scale: drive towards a wall the front PSD sees, compare its distance with the odometry's.
  const auto front =
      std::find_if(spec.psds.begin(), spec.psds.end(), [](const PsdSpec& p) { return std::cos(p.angle) > 0.99; });
  const auto psd_median = [&](size_t i) {
    std::vector<double> v;
    for (const CalibrationSample& s : seq.Hold({}, 0.4)) v.push_back(s.psd[i].distance);
    return Median(v);
  };
  if (front != spec.psds.end()) {
    const size_t i = static_cast<size_t>(front - spec.psds.begin());
    const double before = psd_median(i);
    if (std::isfinite(before) && before > options.min_distance + 0.25 && before < front->max_range * 0.8) {
      say("driving 0.2 m towards the wall ahead for the odometry's scale");
      const Pose2 o0 = seq.Data().odometry;
      seq.Hold({0.1, 0, {}}, 2.0);
      seq.Hold({}, 0.6);
      const double moved = Norm(seq.Data().odometry.Position() - o0.Position());
      const double after = psd_median(i);
      if (moved > 0.05 && std::isfinite(after)) c.odometry_scale = (before - after) / moved;
      seq.Hold({-0.1, 0, {}}, 2.0);
      seq.Hold({}, 0.5);
    } else {
      say("no wall 0.4 to " + FormatNumber(front->max_range * 0.8) + " m ahead: odometry scale not measured (1)");
    }
  }
  c.camera_latency = std::clamp(seq.CameraLatency(), 0.0, 0.09);
  robot.Act({});
  return c;
}

std::string WithCalibration(const std::string& profile_text, const Ros2Profile& profile, const Calibration& c) {
  // Top-level `robot:` and `calibration:` entries (with their indented lines) go; the rest stays,
  // comments included.
  std::istringstream in(profile_text);
  std::ostringstream out;
  bool skipping = false;
  for (std::string line; std::getline(in, line);) {
    const bool top = !line.empty() && line[0] != ' ';  // (a comment in column 0 ends a block too)
    if (top) skipping = line.starts_with("robot:") || line.starts_with("calibration:");
    if (!skipping) out << line << "\n";
  }
  std::string robot = profile.robot.source;
  if (!robot.starts_with(kBuiltinPrefix)) robot = std::filesystem::absolute(robot).lexically_normal().string();
  const auto n = [](double v, double unit) { return FormatNumber(std::round(v * unit) / unit); };
  out << "robot: " << robot << "\n"
      << "calibration:             # fitted by mbl calibrate\n"
      << "  max_accel: " << n(c.max_accel, 1000) << "          # m/s^2\n"
      << "  max_turn_accel_deg: " << n(RadToDeg(c.max_turn_accel), 10) << "  # deg/s^2\n"
      << "  motor_lag: " << n(c.motor_lag, 10000) << "          # s\n"
      << "  deadband: " << n(c.deadband, 10000) << "           # m/s\n"
      << "  odometry_scale: " << n(c.odometry_scale, 10000) << "\n"
      << "  camera_latency: " << n(c.camera_latency, 1000) << "     # s\n";
  return out.str();
}

}  // namespace mbl::ros2
