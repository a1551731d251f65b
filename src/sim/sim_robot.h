#pragma once
// SimRobot: the simulated robot behind the mbl::Robot interface — what a controller gets from
// the simulator is exactly what it would get over the wire from a real robot.
//
// Time: the physics advances in fixed steps (PhysicsOptions::step, 5 ms by default). Sense()
// advances to the next control tick (control_period, 20 ms by default) and returns the newest
// readings; the first call returns the state at t = 0 without advancing. Sensors fire on
// simulated time at whole multiples of their period (rounded to whole physics steps): PSDs at
// psd_rate (50 Hz), the camera at CameraSpec::frame_rate (10 Hz). A frame arrives camera_latency
// after it was taken (rounded to whole physics steps; 0 by default), and is in the packet only
// when one arrived since the previous Sense(); its time is when it was taken. Meanwhile it renders
// on a background thread, from the pose, servo angles and object poses of that moment, so the
// result does not depend on the thread (render_in_background = false renders it at arrival, for
// comparison), and a run uses a second core. Nothing reads the wall clock,
// so the same model, commands and seed give bit-identical SensorData (see HashSensorData).
//
// Sensors:
// - PSDs: a horizontal beam from the sensor's position (at its height) along its angle, through
//   the walls and objects of the RayCaster; readings beyond max_range are +infinity, nearer than
//   min_range read min_range; with psd_noise, as a Sharp sensor reads it (sim/noise.h).
// - Camera: rendered by CameraRenderer from CameraSpec (position, tilt, size, hfov) at the
//   current pan. With a pan servo the pan moves to the commanded angle (Command::camera_pan,
//   clamped to pan_min..pan_max) at pan_speed; without one it stays at CameraSpec::pan. With
//   camera_noise the servo settles a little off its target (the robot believes the target) and
//   images get sensor noise, exposure changes and vignetting.
// - Odometry: integrated from the encoder ticks alone (midpoint rule, every physics step),
//   starting from the start pose. The true pose is TruePose(), for evaluation only.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "core/background_job.h"
#include "core/shared_pool.h"
#include "robot/sensor_data.h"
#include "sim/camera.h"
#include "sim/noise.h"
#include "sim/physics.h"

namespace mbl {

struct SimRobotOptions {
  uint64_t seed = 0;             ///< seed of the robot's own generator, when not given the run's
  PhysicsOptions physics;        ///< fixed step, encoder noise, friction
  double control_period = 0.02;  ///< s, how far each Sense() advances
  double psd_rate = 50;          ///< Hz, PSD measurement rate
  PsdNoise psd_noise;            ///< how the PSDs err (none by default)
  CameraNoise camera_noise;      ///< how the camera and its servo err (none by default)
  bool render_camera = true;     ///< false: no camera images at all (fast runs)
  /// s from taking a frame to its arrival (exposure, read-out, transfer), below one frame period.
  double camera_latency = 0;
  bool render_in_background = true;  ///< false: render a late frame on the calling thread at arrival
  std::optional<Pose2> start;        ///< overrides the model's start pose
  /// The sensor and actuator model in one: PSDs, camera and wheels (physics.wheels).
  void SetNoise(const NoiseModel& noise) {
    psd_noise = noise.psd;
    camera_noise = noise.camera;
    physics.wheels = noise.wheels;
  }
};

class SimRobot final : public Robot {
 public:
  explicit SimRobot(const WorldModel& model, const SimRobotOptions& options = {});
  /// Draws its noise from `rng`, the run's one random generator (it must outlive the robot).
  SimRobot(const WorldModel& model, const SimRobotOptions& options, Rng& rng);

  SensorData Sense() override;
  void Act(const Command& command) override;
  void Recycle(SensorData&& data) override;

  /// Ground truth, for evaluation and display only: never part of SensorData.
  Pose2 TruePose() const { return sim_.RobotPose(); }
  std::optional<GroundTruth> Truth() const override;
  const Simulation& Sim() const { return sim_; }
  const RobotSpec& Spec() const { return sim_.Model().robot; }
  double Time() const { return sim_.Time(); }  ///< s, simulated
  double CameraPan() const { return pan_; }    ///< rad, the servo angle the robot believes
  const SimRobotOptions& Options() const { return options_; }

 private:
  void Init();
  void Advance();      // one physics step, then servo, odometry and the sensors due
  void FireSensors();  // measures the sensors due at the current step
  void MeasurePsds();
  void TakeFrame();
  void RenderInFlight();
  void DeliverFrame();
  void Render(std::span<const WorldObject> objects, const CameraView& view, const CameraNoiseModel::Draws& noise,
              CameraFrame& frame);

  SimRobotOptions options_;
  Simulation sim_;
  std::optional<CameraRenderer> renderer_;
  int64_t control_steps_ = 1, psd_steps_ = 1, camera_steps_ = 1;
  bool sensed_ = false;
  std::vector<PsdReading> psd_;
  std::vector<Vec2> psd_dirs_;        // unit beam directions in the robot frame
  std::optional<CameraFrame> frame_;  // arrived since the last Sense()
  std::vector<uint8_t> spare_rgb_;    // a recycled image buffer for the next frame
  SharedPool<Image> renders_{16};     // noise-free renders (CameraFrame::render), reused when handed back
  uint64_t frame_index_ = 0;
  int64_t latency_steps_ = 0;
  struct InFlight {  // a frame taken, not yet arrived: what it sees, as of when it was taken
    CameraFrame frame;
    CameraView view;
    std::vector<WorldObject> objects;
    int64_t arrival_step = 0;
    CameraNoiseModel::Draws noise;
  };
  std::optional<InFlight> in_flight_;
  double pan_ = 0, pan_target_ = 0, tilt_ = 0;  // pan_: where the robot believes the servo is
  double pan_error_ = 0;                        // rad, where it truly settles, off pan_target_
  double camera_turn_rate_ = 0;                 // rad/s the camera truly turned in the last step
  std::optional<CameraNoiseModel> camera_noise_;
  Pose2 odometry_;
  int64_t ticks_left_ = 0, ticks_right_ = 0;
  BackgroundJob render_job_;  // last: destroyed first, so no render outlives what it reads
};

/// FNV-1a hash of every field of a packet (doubles by their bits), chained through `h`: equal
/// hashes over a run mean bit-identical sensor data.
uint64_t HashSensorData(const SensorData& data, uint64_t h = 0xcbf29ce484222325ull);

}  // namespace mbl
