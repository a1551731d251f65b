#include "sim/noise.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/yaml_input.h"
#include "robot/geometry.h"

namespace mbl {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double Probability(double p, double k) { return std::min(0.5, p * k); }

}  // namespace

double Gaussian(Rng& rng) {
  const double u = 1.0 - rng.Uniform01();  // (0, 1]
  return std::sqrt(-2.0 * std::log(u)) * std::cos(kTwoPi * rng.Uniform01());
}

NoiseModel NoiseModel::Scaled(double k) const {
  NoiseModel m = *this;
  m.psd.sigma *= k;
  m.psd.sigma_at_1m *= k;
  m.psd.fold_back = psd.fold_back && k > 0;
  m.psd.dropout = Probability(psd.dropout, k);
  m.psd.spike = Probability(psd.spike, k);
  m.psd.spike_size *= k;
  m.psd.period = k > 0 ? psd.period : 0;                // a timing, not an error: kept, except at scale 0
  m.psd.grazing_angle = k > 0 ? psd.grazing_angle : 0;  // a geometry, as the period
  m.psd.grazing_dropout = Probability(psd.grazing_dropout, k);
  m.wheels.encoder_noise *= k;
  m.wheels.diameter_error *= k;
  m.wheels.base_error *= k;
  m.wheels.slip *= k;
  m.wheels.motor_lag *= k;
  m.wheels.deadband *= k;
  m.wheels.stall_spin = std::min(1.0, wheels.stall_spin * k);
  m.camera.pixel_noise *= k;
  m.camera.exposure_jitter *= k;
  m.camera.vignetting = std::min(0.9, camera.vignetting * k);
  m.camera.pan_error *= k;
  m.camera.lighting = std::min(0.9, camera.lighting * k);
  m.camera.light_spacing = k > 0 ? camera.light_spacing : 0;
  m.camera.exposure_time = k > 0 ? camera.exposure_time : 0;
  return m;
}

std::vector<std::string> NoiseProfileNames() { return {"ideal", "realistic", "harsh"}; }

NoiseModel RealisticNoise() {
  NoiseModel r;  // every figure and its source: docs/noise.md
  // Sharp GP2D12 class: output voltage about 1/d with a constant spread, so the distance's error
  // grows with d²; folds back below 10 cm; a reading every 38 ms; the emitter's pulse spikes.
  r.psd.sigma = 0.002;
  r.psd.sigma_at_1m = 0.03;
  r.psd.fold_back = true;
  r.psd.dropout = 0.005;
  r.psd.spike = 0.01;
  r.psd.spike_size = 0.03;
  r.psd.period = 0.038;
  // Usable above about 40 degrees between beam and surface: 50 degrees from the normal.
  r.psd.grazing_angle = 0.8727;
  r.psd.grazing_dropout = 0.5;
  // A small differential drive with rubber tyres and geared DC motors under speed control.
  r.wheels.encoder_noise = 0.02;
  r.wheels.diameter_error = 0.001;
  r.wheels.base_error = 0.01;
  r.wheels.slip = 0.01;
  r.wheels.motor_lag = 0.03;
  r.wheels.deadband = 0.01;
  r.wheels.stall_spin = 0.3;
  // An OV6620-class CMOS camera (S/N 48 dB) behind a small lens; a hobby servo (5 us deadband).
  r.camera.pixel_noise = 2;
  r.camera.exposure_jitter = 0.03;
  r.camera.vignetting = 0.2;
  r.camera.pan_error = 0.0087;
  // Warehouse lighting: EN 12464-1 asks a uniformity Emin / Eavg of 0.4 in storage aisles.
  r.camera.lighting = 0.3;
  r.camera.light_spacing = 2.0;
  // Indoors an OV6620 needs about 1/100 s at its default gain.
  r.camera.exposure_time = 0.01;
  return r;
}

std::optional<NoiseModel> NoiseProfile(std::string_view name, const std::optional<NoiseModel>& realistic) {
  if (name == "ideal") return NoiseModel{};
  if (name == "realistic") return realistic ? *realistic : RealisticNoise();
  if (name == "harsh") return (realistic ? *realistic : RealisticNoise()).Scaled(2);
  return std::nullopt;
}

namespace {

// A noise file's keys: section, name, and where the figure lives.
struct NoiseKey {
  std::string_view section, name;
  double* (*number)(NoiseModel&);
  bool* (*flag)(NoiseModel&);
  double min = 0, max = 0;  // the values taken (probabilities up to 1, calibration errors signed)
};

const std::vector<NoiseKey>& NoiseKeys() {
  static const std::vector<NoiseKey> keys = {
      {"psd", "sigma", [](NoiseModel& m) { return &m.psd.sigma; }, nullptr, 0, 1},
      {"psd", "sigma_at_1m", [](NoiseModel& m) { return &m.psd.sigma_at_1m; }, nullptr, 0, 1},
      {"psd", "fold_back", nullptr, [](NoiseModel& m) { return &m.psd.fold_back; }},
      {"psd", "dropout", [](NoiseModel& m) { return &m.psd.dropout; }, nullptr, 0, 1},
      {"psd", "spike", [](NoiseModel& m) { return &m.psd.spike; }, nullptr, 0, 1},
      {"psd", "spike_size", [](NoiseModel& m) { return &m.psd.spike_size; }, nullptr, 0, 10},
      {"psd", "period", [](NoiseModel& m) { return &m.psd.period; }, nullptr, 0, 10},
      {"psd", "grazing_angle", [](NoiseModel& m) { return &m.psd.grazing_angle; }, nullptr, 0, 1.5707963267948966},
      {"psd", "grazing_dropout", [](NoiseModel& m) { return &m.psd.grazing_dropout; }, nullptr, 0, 1},
      {"wheels", "encoder_noise", [](NoiseModel& m) { return &m.wheels.encoder_noise; }, nullptr, 0, 1},
      {"wheels", "diameter_error", [](NoiseModel& m) { return &m.wheels.diameter_error; }, nullptr, -0.5, 0.5},
      {"wheels", "base_error", [](NoiseModel& m) { return &m.wheels.base_error; }, nullptr, -0.5, 0.5},
      {"wheels", "slip", [](NoiseModel& m) { return &m.wheels.slip; }, nullptr, 0, 1},
      {"wheels", "motor_lag", [](NoiseModel& m) { return &m.wheels.motor_lag; }, nullptr, 0, 10},
      {"wheels", "deadband", [](NoiseModel& m) { return &m.wheels.deadband; }, nullptr, 0, 10},
      {"wheels", "stall_spin", [](NoiseModel& m) { return &m.wheels.stall_spin; }, nullptr, 0, 1},
      {"camera", "pixel_noise", [](NoiseModel& m) { return &m.camera.pixel_noise; }, nullptr, 0, 100},
      {"camera", "exposure_jitter", [](NoiseModel& m) { return &m.camera.exposure_jitter; }, nullptr, 0, 1},
      {"camera", "vignetting", [](NoiseModel& m) { return &m.camera.vignetting; }, nullptr, 0, 0.9},
      {"camera", "pan_error", [](NoiseModel& m) { return &m.camera.pan_error; }, nullptr, 0, 1},
      {"camera", "lighting", [](NoiseModel& m) { return &m.camera.lighting; }, nullptr, 0, 0.9},
      {"camera", "light_spacing", [](NoiseModel& m) { return &m.camera.light_spacing; }, nullptr, 0, 100},
      {"camera", "exposure_time", [](NoiseModel& m) { return &m.camera.exposure_time; }, nullptr, 0, 0.1},
  };
  return keys;
}

[[noreturn]] void Fail(const std::string& file, const YAML::Mark& mark, const std::string& message) {
  throw YamlError(file, mark, message);
}

std::string KeysOf(std::string_view section) {
  std::string out;
  for (const NoiseKey& k : NoiseKeys()) {
    if (k.section == section) out += (out.empty() ? "" : ", ") + std::string(k.name);
  }
  return out;
}

}  // namespace

NoiseModel ParseNoiseFile(const std::string& text, const std::string& filename) {
  const YAML::Node root = LoadYaml(text, filename);
  NoiseModel model = RealisticNoise();
  if (root.IsNull()) return model;
  if (!root.IsMap()) Fail(filename, root.Mark(), "expected a map with base, psd, wheels and camera");
  if (const YAML::Node base = root["base"]) {
    const std::string name = base.IsScalar() ? base.Scalar() : "";
    if (name == "ideal") {
      model = NoiseModel{};
    } else if (name != "realistic") {
      Fail(filename, base.Mark(), "expected base: realistic or base: ideal");
    }
  }
  for (const auto& section : root) {
    const std::string name = section.first.IsScalar() ? section.first.Scalar() : "";
    if (name == "base") continue;
    if (name != "psd" && name != "wheels" && name != "camera")
      Fail(filename, section.first.Mark(), "unknown section '" + name + "' (expected base, psd, wheels or camera)");
    if (section.second.IsNull()) continue;
    if (!section.second.IsMap()) Fail(filename, section.second.Mark(), "expected a map of " + name + " figures");
    for (const auto& item : section.second) {
      const std::string key = item.first.IsScalar() ? item.first.Scalar() : "";
      const auto it = std::find_if(NoiseKeys().begin(), NoiseKeys().end(),
                                   [&](const NoiseKey& k) { return k.section == name && k.name == key; });
      if (it == NoiseKeys().end()) {
        Fail(filename, item.first.Mark(), "unknown " + name + " figure '" + key + "' (expected " + KeysOf(name) + ")");
      }
      if (it->flag) {
        try {
          *it->flag(model) = item.second.as<bool>();
        } catch (const YAML::Exception&) {
          Fail(filename, item.second.Mark(), "expected true or false for '" + key + "'");
        }
        continue;
      }
      double value = 0;
      try {
        value = item.second.as<double>();
      } catch (const YAML::Exception&) {
        Fail(filename, item.second.Mark(), "expected a number for '" + key + "'");
      }
      if (!(value >= it->min && value <= it->max)) {
        std::ostringstream range;
        range << "expected a number from " << it->min << " to " << it->max << " for '" << key << "'";
        Fail(filename, item.second.Mark(), range.str());
      }
      *it->number(model) = value;
    }
  }
  return model;
}

double NoisyPsd(double d, double min_range, double max_range, const PsdNoise& noise, Rng& rng, double incidence) {
  const double inf = std::numeric_limits<double>::infinity();
  if (noise.dropout > 0 && rng.Uniform01() < noise.dropout) return inf;
  // At a grazing angle the spot stretches and most of its light reflects away from the detector.
  if (noise.grazing_dropout > 0 && std::isfinite(d) && incidence > noise.grazing_angle) {
    const double p =
        noise.grazing_dropout * (incidence - noise.grazing_angle) / std::max(1e-9, kPi / 2 - noise.grazing_angle);
    if (rng.Uniform01() < p) return inf;
  }
  const bool spike = noise.spike > 0 && rng.Uniform01() < noise.spike;
  if (!std::isfinite(d)) return spike ? max_range - noise.spike_size * rng.Uniform01() : d;
  // Below the minimum range the output voltage falls again: the reading looks farther.
  if (d < min_range) d = noise.fold_back ? min_range * min_range / std::max(d, 1e-3) : min_range;
  const double sigma = noise.sigma + noise.sigma_at_1m * d * d;
  if (sigma > 0) d += sigma * Gaussian(rng);
  if (spike) d -= noise.spike_size * rng.Uniform01();
  if (d > max_range) return inf;
  return std::max(d, min_range);
}

CameraNoiseModel::CameraNoiseModel(const CameraNoise& noise, int width, int height, double focal_px)
    : noise_(noise), focal_px_(focal_px) {
  active_ = noise.pixel_noise > 0 || noise.exposure_jitter > 0 || noise.vignetting > 0 ||
            (noise.exposure_time > 0 && focal_px > 0);
  if (!active_ || width <= 0 || height <= 0) return;
  const auto w = static_cast<size_t>(width), h = static_cast<size_t>(height);
  vignette_.resize(3 * w * h);
  const double cx = 0.5 * (width - 1), cy = 0.5 * (height - 1), r2max = cx * cx + cy * cy;
  for (size_t y = 0; y < h; ++y) {
    for (size_t x = 0; x < w; ++x) {
      const double dx = static_cast<double>(x) - cx, dy = static_cast<double>(y) - cy;
      const double gain = 1.0 - noise.vignetting * (dx * dx + dy * dy) / std::max(r2max, 1.0);
      const auto q = static_cast<uint16_t>(std::lround(256 * std::clamp(gain, 0.0, 1.0)));
      for (size_t c = 0; c < 3; ++c) vignette_[3 * (y * w + x) + c] = q;
    }
  }
  // One table of Gaussian levels, of its own fixed seed; each frame reads a window of it at a
  // random offset, so a frame costs no per-pixel draws.
  if (noise.pixel_noise > 0) {
    Rng table_rng(0x6d626c2d6e6f6973ull);
    table_.resize((size_t{1} << 16) + 3 * w * h);
    for (int8_t& v : table_) {
      v = static_cast<int8_t>(std::clamp(std::lround(noise.pixel_noise * Gaussian(table_rng)), -127L, 127L));
    }
  }
}

CameraNoiseModel::Draws CameraNoiseModel::Draw(Rng& rng, double turn_rate) const {
  Draws d;
  // A turn sweeps the scene across the sensor by f * rate * exposure pixels; forward motion's
  // blur (a zoom of a fraction of a pixel at these speeds) is left out.
  if (noise_.exposure_time > 0 && std::isfinite(turn_rate))
    d.smear = static_cast<float>(std::min(32.0, focal_px_ * std::abs(turn_rate) * noise_.exposure_time));
  if (noise_.exposure_jitter > 0)
    d.gain = static_cast<float>(std::max(0.0, 1.0 + noise_.exposure_jitter * Gaussian(rng)));
  if (!table_.empty()) d.offset = static_cast<uint32_t>(rng.Next() & 0xffff);
  return d;
}

// Each pixel averages the row over the `smear` pixels centred on it (a box of any width, the
// row's border pixels extended). The box covers pixel x + j by the same share for every x, so it
// is a convolution with a few fixed taps (weights in 1/65536).
void CameraNoiseModel::Blur(float smear, Image& image) const {
  const int w = image.width, h = image.height;
  const double lo = 0.5 - 0.5 * smear, hi = 0.5 + 0.5 * smear;  // the box, in pixel x's coordinates
  const int j0 = static_cast<int>(std::floor(lo)), j1 = static_cast<int>(std::ceil(hi)) - 1;
  std::array<uint32_t, 40> taps{};
  const int count = std::min<int>(j1 - j0 + 1, static_cast<int>(taps.size()));
  for (int t = 0; t < count; ++t) {
    const double cover = std::min<double>(hi, j0 + t + 1) - std::max<double>(lo, j0 + t);
    taps[static_cast<size_t>(t)] = static_cast<uint32_t>(std::lround(65536 * std::max(0.0, cover) / smear));
  }
  // Each row into a buffer with its border pixels repeated `pad` times either side, then the taps
  // summed over the interleaved channels (stride 3): plain loops the compiler vectorises.
  const int pad = std::max(-j0, j1 + count);
  const size_t row_bytes = 3 * static_cast<size_t>(w), padded = row_bytes + 6 * static_cast<size_t>(pad);
  row_copy_.resize(padded);
  sums_.resize(row_bytes);
  for (int y = 0; y < h; ++y) {
    uint8_t* row = image.rgb.data() + static_cast<size_t>(y) * row_bytes;
    uint8_t* in = row_copy_.data();
    for (int k = 0; k < pad; ++k) {
      std::copy_n(row, 3, in + 3 * static_cast<size_t>(k));
      std::copy_n(row + row_bytes - 3, 3, in + 3 * static_cast<size_t>(pad + w + k));
    }
    std::copy_n(row, row_bytes, in + 3 * static_cast<size_t>(pad));
    std::fill(sums_.begin(), sums_.end(), 1u << 15);  // (rounding)
    uint32_t* acc = sums_.data();
    for (int t = 0; t < count; ++t) {
      const uint8_t* from = in + 3 * static_cast<ptrdiff_t>(pad + j0 + t);
      const uint32_t weight = taps[static_cast<size_t>(t)];
      for (size_t i = 0; i < row_bytes; ++i) acc[i] += weight * from[i];
    }
    for (size_t i = 0; i < row_bytes; ++i) row[i] = static_cast<uint8_t>(std::min<uint32_t>(255, acc[i] >> 16));
  }
}

void CameraNoiseModel::Apply(const Draws& draws, Image& image) const { Apply(draws, image, image); }

void CameraNoiseModel::Apply(const Draws& draws, const Image& render, Image& out) const {
  // Draws read from a recording index the table and size the blur: bound them as Draw does.
  if (!(draws.smear >= 0 && draws.smear <= 32) || !(draws.gain >= 0 && std::isfinite(draws.gain)) ||
      draws.offset > 0xffff)
    throw std::invalid_argument("camera noise draws out of range (gain >= 0, offset 0..65535, smear 0..32 px)");
  const size_t n = render.rgb.size();
  const bool shaped = static_cast<size_t>(render.width) * static_cast<size_t>(render.height) * 3 == n;
  if (&out != &render) {
    out.width = render.width;
    out.height = render.height;
    out.rgb.resize(n);
    // The blur works in place, and so does the rest after it; without one, the pass below reads
    // the render and writes `out` (no copy first).
    if (active_ && shaped && draws.smear > 1.0f / 16) {
      std::copy(render.rgb.begin(), render.rgb.end(), out.rgb.begin());
      Apply(draws, out);
      return;
    }
    if (!active_ || !shaped || vignette_.size() != n) {
      std::copy(render.rgb.begin(), render.rgb.end(), out.rgb.begin());
      return;
    }
  } else {
    if (!active_ || !shaped) return;
    if (draws.smear > 1.0f / 16) Blur(draws.smear, out);
    if (vignette_.size() != n) return;
  }
  const uint8_t* in = render.rgb.data();
  uint8_t* rgb = out.rgb.data();
  const uint16_t* vig = vignette_.data();
  const auto exposure = static_cast<uint32_t>(std::lround(256 * std::clamp(static_cast<double>(draws.gain), 0.0, 4.0)));
  if (table_.empty()) {
    for (size_t i = 0; i < n; ++i) {
      const uint32_t g = (vig[i] * exposure) >> 8;  // gain, 256 = 1
      rgb[i] = static_cast<uint8_t>(std::min<uint32_t>(255, (in[i] * g + 128) >> 8));
    }
    return;
  }
  const int8_t* noise = table_.data() + draws.offset;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t g = (vig[i] * exposure) >> 8;
    const int v = static_cast<int>((in[i] * g + 128) >> 8) + noise[i];
    rgb[i] = static_cast<uint8_t>(std::clamp(v, 0, 255));
  }
}

}  // namespace mbl
