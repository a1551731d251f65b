// EyeSim `.sim` scenes (see scene_loader.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "robot/robot_file.h"
#include "robot/text_scan.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"

namespace mbl {
namespace {

constexpr double kMm = 0.001;

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Maps `%sim%` to the sim root and makes relative paths relative to the .sim file.
std::string ResolvePath(std::string_view token, const std::string& sim_file, const SceneOptions& options) {
  const std::filesystem::path dir = std::filesystem::path(sim_file).parent_path();
  std::string path(token);
  if (path.starts_with("%sim%")) {
    const std::string root = options.sim_root.empty() ? dir.string() : options.sim_root;
    path = (root.empty() ? std::string(".") : root) + path.substr(5);
  }
  std::filesystem::path p(path);
  if (p.is_relative() && !path.starts_with("%sim%")) p = dir / p;
  return p.lexically_normal().string();
}

struct Line {
  const std::string& file;
  const TextLine& text;
  std::vector<Token> tokens;

  bool IsNumber(size_t i) const {
    double ignored = 0;
    return i < tokens.size() && TryParseNumber(tokens[i].text, ignored);
  }
  double Number(size_t i, std::string_view what) const {
    if (i >= tokens.size()) {
      throw InputError({file, text.number, static_cast<int>(text.text.size()) + 1},
                       "expected " + std::string(what) + " (a number), got end of line");
    }
    return ParseNumber(file, text.number, tokens[i], what);
  }
  Pose2 Pose(size_t i, std::string_view what, bool angle_optional = false) const {
    const std::string w(what);
    Pose2 p{Number(i, w + " x in mm") * kMm, Number(i + 1, w + " y in mm") * kMm, 0};
    if (!angle_optional || i + 2 < tokens.size()) p.theta = WrapDegrees(Number(i + 2, w + " angle in degrees"));
    if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate)) {
      throw InputError({file, text.number, tokens[i].column}, "coordinates beyond 10 km");
    }
    return p;
  }
  SourceLocation Where(size_t i) const {
    return {file, text.number, i < tokens.size() ? tokens[i].column : static_cast<int>(text.text.size()) + 1};
  }
  const Token& Word(size_t i, std::string_view what) const {
    if (i >= tokens.size()) throw InputError(Where(i), "expected " + std::string(what));
    return tokens[i];
  }
};

std::string ReadOrFail(const FileReader& read, const std::string& path, const Line& l, size_t token,
                       const SceneOptions& options) {
  std::optional<std::string> text = read(path);
  if (!text) {
    std::string message = "cannot open file '" + path + "'";
    // Shared EyeSim scenes point into the original EyeSim tree: say how to map it.
    if (l.tokens[token].text.starts_with("%sim%")) {
      message += options.sim_root.empty() ? " (%sim% is the .sim's directory unless --sim-root DIR is given)"
                                          : " (%sim% is '" + options.sim_root + "')";
    }
    throw InputError(l.Where(token), message);
  }
  return std::move(*text);
}

}  // namespace

WorldModel ParseSim(std::string_view text, const std::string& filename, const SceneOptions& options,
                    const FileReader& read) {
  std::optional<WorldModel> world;
  std::vector<WorldObject> objects;
  std::optional<TargetZone> target;
  std::optional<RobotSpec> robot;
  std::optional<Pose2> robot_pose;
  std::optional<NoiseModel> robot_noise, scene_noise;
  std::vector<LoadWarning> warnings;
  std::vector<std::string> files;
  auto warn = [&](const Line& l, size_t i, const std::string& message) {
    warnings.push_back({filename, l.text.number, l.Where(i).column, message});
  };

  for (const TextLine& text_line : SplitLines(text)) {
    Line l{filename, text_line, SplitTokens(text_line.text, "#")};
    if (l.tokens.empty()) continue;
    const std::string key = Lower(l.tokens[0].text);
    if (key == "world" || key == "maze") {
      const std::string path = ResolvePath(l.Word(1, "a world or maze file name").text, filename, options);
      if (world) {
        warn(l, 0, "a second world; ignored");
        continue;
      }
      const std::string world_text = ReadOrFail(read, path, l, 1, options);
      const std::string ext = Lower(std::filesystem::path(path).extension().string());
      if (ext == ".sim") throw InputError(l.Where(1), "a .sim scene cannot include another .sim scene");
      world = ParseScene(world_text, path, options, read);
      files.push_back(path);
    } else if (key == "object") {
      const Pose2 pose = l.Pose(1, "object position");
      const double friction = l.IsNumber(4) ? l.Number(4, "object friction") : WorldObject{}.friction;
      if (!(friction >= 0 && friction <= 100)) throw InputError(l.Where(4), "friction must be 0..100");
      const size_t model_at = l.IsNumber(4) ? 5 : 4;
      const std::string model = model_at < l.tokens.size() ? std::string(l.tokens[model_at].text) : "";
      WorldObject o = Lower(std::filesystem::path(model).filename().string()).find("can") != std::string::npos
                          ? MakeCan(pose, model)
                          : MakeBox(pose, model);
      o.friction = friction;
      objects.push_back(o);
    } else if (key == "noise") {
      // noise FILE.yaml: this scene's noise figures, over the robot's (an MBL extension).
      if (scene_noise) throw InputError(l.Where(0), "a second noise file");
      const std::string path = ResolvePath(l.Word(1, "a noise file name (.yaml)").text, filename, options);
      scene_noise = ParseNoiseFile(ReadOrFail(read, path, l, 1, options), path);
      files.push_back(path);
    } else if (key == "post") {
      // post x y R G B: a fixed coloured post (an MBL extension; landmarks and targets).
      if (l.tokens.size() != 6) throw InputError(l.Where(3), "expected post x y R G B (mm, colour 0..255)");
      auto channel = [&](size_t i) {
        const double v = l.Number(i, "a colour channel 0..255");
        if (!(v >= 0 && v <= 255 && v == std::floor(v)))
          throw InputError(l.Where(i), "expected a colour channel 0..255");
        return static_cast<uint8_t>(v);
      };
      const Vec2 at{l.Number(1, "post x in mm") * kMm, l.Number(2, "post y in mm") * kMm};
      if (!(std::fabs(at.x) <= kMaxCoordinate && std::fabs(at.y) <= kMaxCoordinate)) {
        throw InputError(l.Where(1), "coordinates beyond 10 km");
      }
      objects.push_back(MakePost(at, {channel(3), channel(4), channel(5)}));
    } else if (key == "box") {
      // box x y phi [side]: the blue box to push (an MBL extension; A2).
      if (l.tokens.size() > 5) throw InputError(l.Where(5), "expected box x y phi [side] (mm, degrees, mm)");
      WorldObject box = MakeBox(l.Pose(1, "box position"), "push-box");
      box.radius = 0.075;  // 15 cm: wider than half the robot, so a push at its face stays on it
      box.height = 0.06;   // lower than the camera (7 cm), which sees over it while pushing
      if (l.tokens.size() == 5) {
        const double side = l.Number(4, "box side in mm") * kMm;
        if (!(side >= 0.02 && side <= 1)) throw InputError(l.Where(4), "box side must be 20..1000 mm");
        box.radius = side / 2;
      }
      box.colour = kPushBoxColour;
      objects.push_back(box);
    } else if (key == "target") {
      // target x y [radius]: where the box is to go, marked by a green post (an MBL extension; A2).
      if (l.tokens.size() < 3 || l.tokens.size() > 4)
        throw InputError(l.Where(l.tokens.size() < 3 ? l.tokens.size() : 4), "expected target x y [radius] (mm)");
      if (target) throw InputError(l.Where(0), "a second target (a scene has one target zone)");
      const Pose2 at = l.Pose(1, "target position", true);
      TargetZone zone{at.Position()};
      if (l.tokens.size() == 4) {
        zone.radius = l.Number(3, "target radius in mm") * kMm;
        if (!(zone.radius >= 0.1 && zone.radius <= 5))
          throw InputError(l.Where(3), "target radius must be 100..5000 mm");
      }
      target = zone;
      objects.push_back(MakePost(zone.centre, kTargetColour));
    } else if (key == "can") {
      objects.push_back(MakeCan(l.Pose(1, "can position", true)));
    } else if (key == "robi" || key == "robot") {
      if (robot) {
        warn(l, 0, "a second robot; only one robot is simulated");
        continue;
      }
      const std::string_view name = l.Word(1, "a robot file or name").text;
      const bool is_file = name.find('/') != std::string_view::npos || Lower(name).ends_with(".robi");
      if (is_file) {
        const std::string path = ResolvePath(name, filename, options);
        robot = ParseRobi(ReadOrFail(read, path, l, 1, options), path);
        files.push_back(path);
        robot_noise = LoadRobotNoise(path, read);  // NAME.noise.yaml beside NAME.robi, if any
        if (robot_noise) files.push_back(RobotNoisePath(path));
      } else {
        robot = BuiltinRobot(std::string(name));
        if (!robot) {
          throw InputError(l.Where(1), "unknown robot '" + std::string(name) + "' (built-in: S4Y); give a .robi file");
        }
      }
      // robi FILE [program] [x y phi]: the program (a controller binary for EyeSim) is not used.
      const size_t pose_at = l.IsNumber(2) ? 2 : 3;
      if (pose_at < l.tokens.size()) robot_pose = l.Pose(pose_at, "robot position");
    } else {
      warn(l, 0, "unknown keyword '" + std::string(l.tokens[0].text) + "'; line ignored");
    }
  }

  WorldModel out;
  if (world) {
    out = std::move(*world);
  } else {
    warnings.push_back({filename, 0, 0, "no world or maze given; the scene has no walls"});
  }
  out.name = SceneName(filename);
  for (WorldObject& o : objects) {
    if (o.kind == ObjectKind::kCan) out.goals.push_back(o.pose.Position());
    out.objects.push_back(std::move(o));
  }
  out.target = target;
  if (robot) out.robot = std::move(*robot);
  out.noise = scene_noise ? scene_noise : robot_noise;
  if (robot_pose) out.start = *robot_pose;
  out.warnings.insert(out.warnings.begin(), warnings.begin(), warnings.end());
  out.files.insert(out.files.end(), files.begin(), files.end());
  return out;
}

}  // namespace mbl
