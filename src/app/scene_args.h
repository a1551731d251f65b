#pragma once
// The scene arguments every world-using command shares: `[SCENE] [--cell-size M]
// [--sim-root DIR] [--goal X,Y]`, and number-list option parsing ("X,Y", "X,Y,DEG").
#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

#include "sim/scene_loader.h"

namespace mbl::app {

struct SceneArgs {
  std::string scene;                            ///< the SCENE positional ("" = the built-in default scene)
  double cell_size = SceneOptions{}.cell_size;  ///< m
  std::string sim_root;                         ///< `%sim%` in .sim files
  std::string goal;                             ///< "X,Y" in metres, "" = none
};

/// Adds the SCENE positional and --cell-size, --sim-root, --goal to `cmd`. Keep the pointer in
/// the command's callback.
std::shared_ptr<SceneArgs> AddSceneArgs(CLI::App& cmd);

/// The SceneOptions the arguments describe (InputError for a malformed --goal).
SceneOptions ToSceneOptions(const SceneArgs& args);

/// Loads the scene the arguments name (InputError on bad input: exit 2).
WorldModel LoadScene(const SceneArgs& args);

/// Parses exactly `count` comma-separated numbers, e.g. "1.5,2" for --goal or "1,2,90" for
/// --pose; InputError naming `option` otherwise.
std::vector<double> ParseNumberList(const std::string& text, size_t count, const std::string& option);
/// "X,Y" in metres, each within kMaxCoordinate.
Vec2 ParsePoint(const std::string& text, const std::string& option);
/// "X,Y,DEG": a point as ParsePoint and a heading in degrees (any finite value, wrapped).
Pose2 ParsePose(const std::string& text, const std::string& option);

}  // namespace mbl::app
