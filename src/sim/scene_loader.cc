// LoadScene: dispatch by extension, the built-in default scene, the default robot and --goal.
#include "sim/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "robot/robot_file.h"
#include "robot/text_scan.h"
#include "sim/builtin_files.h"
#include "sim/scene_build.h"

namespace mbl {
namespace {

constexpr std::string_view kDefaultScene = "worlds/default.sim";

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Reads "builtin:PATH" names from the compiled-in files and nothing else.
std::optional<std::string> ReadBuiltin(const std::string& path) {
  if (auto text = BuiltinFileNamed(path)) return std::string(*text);
  return std::nullopt;
}

}  // namespace

FileReader DiskReader() {
  return [](const std::string& path) -> std::optional<std::string> {
    // Missing: the caller says where it was named. Anything else wrong with it (a directory,
    // too large, not UTF-8) is reported as such.
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return std::nullopt;
    return ReadTextFile(path);
  };
}

WorldModel ParseScene(std::string_view text, const std::string& filename, const SceneOptions& options,
                      const FileReader& read) {
  const std::string ext = Lower(std::filesystem::path(filename).extension().string());
  if (ext == ".sim") return ParseSim(text, filename, options, read);
  if (ext == ".wld") return ParseWld(text, filename);
  if (ext == ".maz") return ParseMaz(text, filename);
  if (ext == ".txt") return ParseMicromouse(text, filename, options.cell_size);
  throw InputError({filename, 0, 0}, "unknown scene type '" + ext + "' (expected .sim, .wld, .maz or micromouse .txt)");
}

std::optional<RobotSpec> BuiltinRobot(const std::string& name) {
  const std::string path = "robots/" + Lower(name) + ".robi";
  if (auto text = BuiltinFile(path)) return ParseRobi(*text, std::string(kBuiltinPrefix) + path);
  return std::nullopt;
}

RobotSpec LoadRobot(const std::string& name_or_path) {
  if (name_or_path.find('/') == std::string::npos && !Lower(name_or_path).ends_with(".robi")) {
    if (auto robot = BuiltinRobot(name_or_path)) return *robot;
    throw InputError({"<command line>", 0, 0},
                     "unknown robot '" + name_or_path + "' (built-in: S4Y); give a .robi file");
  }
  return LoadRobi(name_or_path);
}

std::string RobotNoisePath(const std::string& robi_path) {
  const std::filesystem::path p(robi_path);
  return (p.parent_path() / p.stem()).string() + ".noise.yaml";
}

std::optional<NoiseModel> LoadRobotNoise(const std::string& name_or_path, const FileReader& read) {
  if (name_or_path.find('/') == std::string::npos && !Lower(name_or_path).ends_with(".robi")) return std::nullopt;
  const std::string path = RobotNoisePath(name_or_path);
  const std::optional<std::string> text = read(path);
  if (!text) return std::nullopt;
  return ParseNoiseFile(*text, path);
}

WorldModel LoadScene(const std::string& path, const SceneOptions& options) {
  if (!(options.cell_size > 0 && options.cell_size <= 100)) {
    throw InputError({"--cell-size", 0, 0}, "cell size must be between 0 and 100 m");
  }
  const bool builtin = path.empty();
  const std::string name = builtin ? std::string(kBuiltinPrefix) + std::string(kDefaultScene) : path;
  const FileReader read = builtin ? FileReader(ReadBuiltin) : DiskReader();
  const std::optional<std::string> text = read(name);
  if (!text) throw InputError({path, 0, 0}, "cannot open file");
  WorldModel world = ParseScene(*text, name, options, read);
  world.files.insert(world.files.begin(), name);
  if (world.robot.source.empty()) world.robot = *BuiltinRobot("S4Y");  // scenes without a .sim robot
  if (options.goal) AddGoalCan(world, {options.goal->x, options.goal->y, 0});
  FinishScene(world, name);
  return world;
}

}  // namespace mbl
