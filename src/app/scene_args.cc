#include "app/scene_args.h"

#include <cmath>

#include "robot/text_scan.h"
#include "sim/world.h"

namespace mbl::app {

std::shared_ptr<SceneArgs> AddSceneArgs(CLI::App& cmd) {
  auto args = std::make_shared<SceneArgs>();
  cmd.add_option("SCENE", args->scene,
                 "Scene file: .sim, .wld, .maz or micromouse .txt (default: the built-in warehouse)");
  cmd.add_option("--cell-size", args->cell_size, "Micromouse cell size in metres")->capture_default_str();
  cmd.add_option("--sim-root", args->sim_root,
                 "Directory that %sim% in .sim files stands for (default: the .sim's directory)");
  cmd.add_option("--goal", args->goal, "Extra goal X,Y in metres (a red can stands there)");
  return args;
}

std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& option) {
  std::vector<double> values;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string_view part =
        std::string_view(text).substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double v = 0;
    if (!TryParseNumber(part, v)) break;
    values.push_back(v);
    if (comma == std::string::npos) {
      if (values.size() == count) return values;
      break;
    }
    start = comma + 1;
  }
  throw InputError({option, 0, 0},
                   "expected " + std::to_string(count) + " comma-separated numbers, got '" + text + "'");
}

namespace {

Vec2 InRange(Vec2 p, const std::string& text, const std::string& option) {
  if (!(std::fabs(p.x) <= kMaxCoordinate && std::fabs(p.y) <= kMaxCoordinate)) {
    throw InputError({option, 0, 0}, "coordinates beyond 10 km ('" + text + "')");
  }
  return p;
}

}  // namespace

Vec2 ParsePoint(const std::string& text, const std::string& option) {
  const std::vector<double> xy = ParseNumberList(text, 2, option);
  return InRange({xy[0], xy[1]}, text, option);
}

Pose2 ParsePose(const std::string& text, const std::string& option) {
  const std::vector<double> p = ParseNumberList(text, 3, option);
  const Vec2 xy = InRange({p[0], p[1]}, text, option);
  return {xy.x, xy.y, WrapDegrees(p[2])};
}

SceneOptions ToSceneOptions(const SceneArgs& args) {
  SceneOptions options;
  options.cell_size = args.cell_size;
  options.sim_root = args.sim_root;
  if (!args.goal.empty()) {
    options.goal = ParsePoint(args.goal, "--goal");
  }
  return options;
}

WorldModel LoadScene(const SceneArgs& args) { return mbl::LoadScene(args.scene, ToSceneOptions(args)); }

}  // namespace mbl::app
