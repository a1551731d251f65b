#include "robot/robot_file.h"

#include <algorithm>
#include <optional>
#include <tuple>

#include "robot/text_scan.h"

namespace mbl {
namespace {

constexpr double kMm = 0.001;

// The tokens of one line and where they came from, with typed accessors that throw located errors.
class Fields {
 public:
  Fields(const std::string& file, const TextLine& line, std::vector<Token> tokens)
      : file_(file), line_(line), tokens_(std::move(tokens)) {}

  size_t size() const { return tokens_.size(); }
  const Token& at(size_t i) const { return tokens_[i]; }

  double Number(size_t i, std::string_view what) const { return ParseNumber(file_, line_.number, Get(i, what), what); }
  int Int(size_t i, std::string_view what) const { return ParseInt(file_, line_.number, Get(i, what), what); }
  bool IsNumber(size_t i) const {
    double ignored = 0;
    return i < tokens_.size() && TryParseNumber(tokens_[i].text, ignored);
  }
  [[noreturn]] void Fail(size_t i, const std::string& message) const {
    throw InputError({file_, line_.number, Column(i)}, message);
  }

 private:
  // Where token i is, or just past the end of the line when it is missing.
  int Column(size_t i) const {
    if (i < tokens_.size()) return tokens_[i].column;
    return static_cast<int>(line_.text.size()) + 1;
  }
  const Token& Get(size_t i, std::string_view what) const {
    if (i >= tokens_.size()) Fail(i, "expected " + std::string(what) + " (a number), got end of line");
    return tokens_[i];
  }

  const std::string& file_;
  const TextLine& line_;
  std::vector<Token> tokens_;
};

// "SERVOn(min,max)": a servo-driven axis with its range in degrees.
std::optional<std::pair<double, double>> ParseServo(const Fields& f, size_t i, std::string_view prefix,
                                                    const std::string& file, int line) {
  const Token& t = f.at(i);
  if (!t.text.starts_with(prefix)) return std::nullopt;
  std::string_view rest = t.text.substr(prefix.size());
  const size_t comma = rest.find(',');
  if (rest.size() < 2 || rest.front() != '(' || rest.back() != ')' || comma == std::string_view::npos) {
    f.Fail(i, "expected " + std::string(prefix) + "(min,max) in degrees, got '" + std::string(t.text) + "'");
  }
  const int open_col = t.column + static_cast<int>(prefix.size()) + 1;
  const Token lo{rest.substr(1, comma - 1), open_col};
  const Token hi{rest.substr(comma + 1, rest.size() - comma - 2), open_col + static_cast<int>(comma)};
  const double min = ParseNumber(file, line, lo, "servo minimum angle in degrees");
  const double max = ParseNumber(file, line, hi, "servo maximum angle in degrees");
  if (min > max) f.Fail(i, "servo minimum angle is greater than its maximum");
  return std::pair{DegToRad(min), DegToRad(max)};
}

// camera x y z (pan|SERVO1(min,max)) (tilt|SERVO2(min,max)) [A B]
// A B is the image width and height in pixels (EyeSim 6) or, in the EyeSimVR/LabBot form, the
// maximum pan and tilt in degrees. Every EyeSim camera resolution is 4:3 (80x60 ... 640x480) and
// no angle exceeds 180, so a 4:3 pair or a value above 180 is a resolution; otherwise angles.
CameraSpec ParseCamera(const Fields& f, const std::string& file, int line) {
  CameraSpec cam;
  cam.position = {f.Number(1, "camera x in mm") * kMm, f.Number(2, "camera y in mm") * kMm,
                  f.Number(3, "camera z in mm") * kMm};
  if (f.size() > 4) {
    if (auto servo = ParseServo(f, 4, "SERVO1", file, line)) {
      cam.pan_servo = true;
      std::tie(cam.pan_min, cam.pan_max) = *servo;
      cam.pan = std::clamp(0.0, cam.pan_min, cam.pan_max);
    } else {
      cam.pan = DegToRad(f.Number(4, "camera pan angle in degrees or SERVO1(min,max)"));
    }
  }
  if (f.size() > 5) {
    if (auto servo = ParseServo(f, 5, "SERVO2", file, line)) {
      cam.tilt_servo = true;
      std::tie(cam.tilt_min, cam.tilt_max) = *servo;
      cam.tilt = std::clamp(cam.tilt, cam.tilt_min, cam.tilt_max);
    } else {
      cam.tilt = DegToRad(f.Number(5, "camera tilt angle in degrees or SERVO2(min,max)"));
    }
  }
  if (f.size() > 6) {
    const double a = f.Number(6, "camera image width in pixels (or maximum pan in degrees)");
    const double b = f.Number(7, "camera image height in pixels (or maximum tilt in degrees)");
    if (a * 3 == b * 4 || a > 180 || b > 180) {
      const int w = f.Int(6, "camera image width in pixels");
      const int h = f.Int(7, "camera image height in pixels");
      if (w < 1 || h < 1 || w > 8192 || h > 8192) f.Fail(6, "camera image size must be 1..8192 pixels");
      cam.width = w;
      cam.height = h;
    } else {
      if (a < 0 || b < 0) f.Fail(6, "maximum camera pan and tilt must not be negative");
      cam.pan_servo = a > 0;
      cam.pan_min = -DegToRad(a);
      cam.pan_max = DegToRad(a);
      cam.tilt_servo = b > 0;
      cam.tilt_min = -DegToRad(b);
      cam.tilt_max = DegToRad(b);
    }
  }
  return cam;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

RobotSpec ParseRobi(std::string_view text, const std::string& filename) {
  RobotSpec robot;
  robot.source = filename;
  for (const TextLine& line : SplitLines(text)) {
    Fields f(filename, line, SplitTokens(line.text));
    if (f.size() == 0) continue;
    const std::string_view key = f.at(0).text;
    if (key == "name") {
      std::string_view rest = Trim(line.text.substr(static_cast<size_t>(f.at(0).column - 1) + key.size()));
      if (rest.size() >= 2 && rest.front() == '"' && rest.back() == '"') rest = rest.substr(1, rest.size() - 2);
      if (!rest.empty()) robot.name = std::string(rest);
    } else if (key == "diameter") {
      robot.diameter = f.Number(1, "robot diameter in mm") * kMm;
      if (robot.diameter <= 0) f.Fail(1, "robot diameter must be positive");
    } else if (key == "speed") {
      robot.max_speed = f.Number(1, "maximum speed in mm/s") * kMm;
      if (robot.max_speed <= 0) f.Fail(1, "maximum speed must be positive");
    } else if (key == "turn") {
      robot.max_turn = DegToRad(f.Number(1, "maximum turn rate in deg/s"));
      if (robot.max_turn <= 0) f.Fail(1, "maximum turn rate must be positive");
    } else if (key == "mass") {
      robot.mass = f.Number(1, "mass in kg");
      if (robot.mass <= 0) f.Fail(1, "mass must be positive");
    } else if (key == "drive") {
      if (f.size() > 1) robot.drive = std::string(f.at(1).text);
    } else if (key == "psd") {
      // psd NAME [id] x y z angle: the id is present when five numbers follow the name.
      PsdSpec psd;
      if (f.size() < 2) f.Fail(1, "expected a PSD name");
      psd.name = std::string(f.at(1).text);
      size_t i = 2;
      if (f.IsNumber(6)) psd.id = f.Int(i++, "PSD id");
      psd.position = {f.Number(i, "PSD x in mm") * kMm, f.Number(i + 1, "PSD y in mm") * kMm,
                      f.Number(i + 2, "PSD z in mm") * kMm};
      psd.angle = WrapDegrees(f.Number(i + 3, "PSD angle in degrees"));
      robot.psds.push_back(psd);
    } else if (key == "camera") {
      robot.camera = ParseCamera(f, filename, line.number);
    } else if (key == "wheel") {
      robot.wheel.diameter = f.Number(1, "wheel diameter in mm") * kMm;
      robot.wheel.max_rate = DegToRad(f.Number(2, "maximum wheel rotational velocity in deg/s"));
      robot.wheel.ticks_per_rev = f.Int(3, "encoder ticks per revolution");
      robot.wheel.base = f.Number(4, "wheel base in mm") * kMm;
      if (robot.wheel.diameter <= 0 || robot.wheel.base <= 0 || robot.wheel.ticks_per_rev <= 0 ||
          robot.wheel.max_rate <= 0) {
        f.Fail(1, "wheel diameter, speed, ticks and base must be positive");
      }
    }
    // Any other keyword (model, axis, collider, lidar, ...) is ignored, as EyeSim does.
  }
  return robot;
}

RobotSpec LoadRobi(const std::string& path) { return ParseRobi(ReadTextFile(path), path); }

}  // namespace mbl
