#pragma once
// The sensor and actuator model: what real parts do that the ideal simulation does not. Every
// draw comes from the run's one seeded generator, so a noisy run is as reproducible as an ideal
// one; a model whose figures are all zero draws nothing (the ideal runs of before, bit for bit).
// The realistic figures and their sources: docs/noise.md.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/rng.h"
#include "robot/sensor_data.h"

namespace mbl {

/// Sharp GP2D-style infrared distance sensors (triangulation).
struct PsdNoise {
  double sigma = 0;        ///< m, standard deviation of every reading
  double sigma_at_1m = 0;  ///< m, added standard deviation at 1 m; it grows with distance squared
  bool fold_back = false;  ///< nearer than the minimum range a reading folds back (min² / d) instead of clamping
  double dropout = 0;      ///< probability that a reading is lost (reads nothing in range)
  double spike = 0;        ///< probability of a spike (the emitter's pulse): the reading is nearer
  double spike_size = 0;   ///< m, a spike reads up to this much nearer (uniform)
  double period = 0;       ///< s between readings; 0: the robot's PSD rate (not scaled; scale 0 drops it)
  /// rad from the surface's normal beyond which the spot's reflection misses the detector more
  /// and more (not scaled; scale 0 drops it)
  double grazing_angle = 0;
  double grazing_dropout = 0;  ///< probability that a reading is lost at 90°, rising linearly from grazing_angle
  friend bool operator==(const PsdNoise&, const PsdNoise&) = default;
};

/// Wheels, encoders and motors (UMBmark's systematic errors, slip, motor response).
struct WheelNoise {
  double encoder_noise = 0;   ///< relative standard deviation of each wheel's travel per physics step
  double diameter_error = 0;  ///< relative: the left wheel is 1 + e of nominal, the right 1 - e
  double base_error = 0;      ///< relative: the true wheel base is 1 + e of nominal
  double slip = 0;            ///< relative over-count of a wheel's travel per m/s² of its acceleration
  double motor_lag = 0;       ///< s, the motors' first-order time constant
  double deadband = 0;        ///< m/s: a wheel commanded slower than this does not turn
  /// 0..1: against a wall or a heavy object, this share of the wheels' set-point travel that the
  /// body does not make is counted anyway (the wheels spin on the floor)
  double stall_spin = 0;
  friend bool operator==(const WheelNoise&, const WheelNoise&) = default;
};

/// The camera and its pan servo.
struct CameraNoise {
  double pixel_noise = 0;      ///< 8-bit levels, standard deviation of each pixel channel
  double exposure_jitter = 0;  ///< relative standard deviation of each frame's brightness
  double vignetting = 0;       ///< relative brightness fall-off at the image's corners
  double pan_error = 0;        ///< rad, standard deviation of where the servo settles about its target
  double lighting = 0;         ///< 0..1, how much darker a wall is midway between ceiling lights than under one
  double light_spacing = 0;    ///< m between ceiling lights (not scaled; scale 0 drops it)
  double exposure_time = 0;    ///< s: turning smears the image by the turn in this time (not scaled)
  friend bool operator==(const CameraNoise&, const CameraNoise&) = default;
};

struct NoiseModel {
  PsdNoise psd;
  WheelNoise wheels;
  CameraNoise camera;
  friend bool operator==(const NoiseModel&, const NoiseModel&) = default;
  bool Ideal() const { return *this == NoiseModel{}; }
  /// Every figure times k >= 0 (probabilities at most 1/2; fold-back and the PSD period kept
  /// while k > 0): k = 0 is the ideal model.
  NoiseModel Scaled(double k) const;
};

/// The built-in realistic figures (the S4Y's parts; docs/noise.md cites them).
NoiseModel RealisticNoise();
/// The named profiles: ideal (all zero), realistic (`realistic`, else the built-in figures),
/// harsh (twice realistic); nullopt for another name.
std::optional<NoiseModel> NoiseProfile(std::string_view name, const std::optional<NoiseModel>& realistic = {});
/// Their names, in that order.
std::vector<std::string> NoiseProfileNames();

/// A noise file (YAML: docs/noise.md "Noise files"): the realistic figures of a robot (beside its
/// .robi as NAME.noise.yaml) or of a scene (`noise FILE` in a .sim). Sections psd, wheels and
/// camera of `key: value`; figures not given keep those of `base` (realistic, the default, or
/// ideal). Throws InputError naming the file, line and column of a bad key or value.
NoiseModel ParseNoiseFile(const std::string& text, const std::string& filename);

/// A standard normal number from the generator's uniforms (Box-Muller; not
/// std::normal_distribution, whose algorithm differs between standard libraries).
double Gaussian(Rng& rng);

/// A PSD reading `d` (m, +infinity: nothing in range) as the sensor reports it; `incidence` (rad)
/// is the beam's angle to the normal of the surface it hit (0: head-on).
double NoisyPsd(double d, double min_range, double max_range, const PsdNoise& noise, Rng& rng, double incidence = 0);

/// Camera noise: motion blur, per-pixel sensor noise, each frame's exposure, vignetting. Draw()
/// takes the frame's random numbers (on the simulation's thread, in order); Apply() may then run
/// on the render thread.
class CameraNoiseModel {
 public:
  /// `focal_px`: the lens's focal length in pixels (how far a turn smears the image).
  CameraNoiseModel(const CameraNoise& noise, int width, int height, double focal_px = 0);
  bool Active() const { return active_; }
  using Draws = CameraNoiseDraws;
  /// `turn_rate`: rad/s the camera turns (robot and servo) while the frame is exposed.
  Draws Draw(Rng& rng, double turn_rate = 0) const;
  void Apply(const Draws& draws, Image& image) const;
  /// `out` = `render` with the noise applied (the same pixels as Apply in place).
  void Apply(const Draws& draws, const Image& render, Image& out) const;

 private:
  bool active_ = false;
  std::vector<uint16_t> vignette_;  // per pixel and channel, 256 = 1 (integers: it vectorises)
  std::vector<int8_t> table_;       // Gaussian levels, a window of it per frame
  CameraNoise noise_;
  double focal_px_ = 0;
  mutable std::vector<uint8_t> row_copy_;  // the blur's copy of one row, padded (render thread only)
  mutable std::vector<uint32_t> sums_;     // and its sums
  void Blur(float smear, Image& image) const;
};

}  // namespace mbl
