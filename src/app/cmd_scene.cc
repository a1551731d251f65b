// `mbl scene [SCENE] [--json]`: the parsed world (walls, objects, goals, robot, start, warnings).
#include <iomanip>
#include <iostream>

#include "app/commands.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "sim/world_info.h"

namespace mbl::app {
namespace {

void PrintSummary(const WorldModel& w) {
  const Bounds b = WorldBounds(w);
  size_t cans = 0, posts = 0;
  for (const WorldObject& o : w.objects) {
    cans += o.kind == ObjectKind::kCan;
    posts += o.kind == ObjectKind::kPost;
  }
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "scene " << w.name << " (" << (w.files.empty() ? "" : w.files.front()) << ")\n"
            << "  walls:   " << w.walls.size() << " segments, " << TotalWallLength(w) << " m in total\n"
            << "  extent:  (" << b.min.x << ", " << b.min.y << ") to (" << b.max.x << ", " << b.max.y << ") m\n"
            << "  objects: " << cans << " cans, " << w.objects.size() - cans - posts << " boxes, " << posts
            << " posts\n"
            << "  goals:  ";
  if (w.goals.empty()) std::cout << " none";
  for (const Vec2& g : w.goals) std::cout << " (" << g.x << ", " << g.y << ")";
  std::cout << "\n  robot:   " << w.robot.name << ", " << w.robot.diameter << " m, " << w.robot.psds.size() << " PSDs";
  if (w.robot.camera) std::cout << ", camera " << w.robot.camera->width << "x" << w.robot.camera->height;
  std::cout << "\n  start:   (" << w.start.x << ", " << w.start.y << ") heading " << std::setprecision(1)
            << RadToDeg(w.start.theta) << " deg\n";
  std::cout << "  warnings: " << w.warnings.size() << "\n";
  for (const LoadWarning& warning : w.warnings) {
    std::cout << "    " << FormatLocated({warning.file, warning.line, warning.column}, warning.message) << "\n";
  }
}

}  // namespace

void AddSceneCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("scene", "Load a scene and print what was parsed: walls, objects, goals, robot, start");
  auto args = AddSceneArgs(*cmd);
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON (metres, degrees) instead of a summary");
  cmd->callback([args, json] {
    const WorldModel world = LoadScene(*args);
    if (*json) {
      std::cout << WorldToJson(world).dump(2) << "\n";
    } else {
      PrintSummary(world);
    }
  });
}

}  // namespace mbl::app
