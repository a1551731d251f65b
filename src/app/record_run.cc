#include "app/record_run.h"

#include "app/builtins.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/file.h"
#include "learn/qtable.h"
#include "nav/nav_config.h"
#include "nav/nav_monitors.h"
#include "robot/camera_model.h"
#include "robot/robot_file.h"
#include "sim/builtin_files.h"
#include "sim/scene_build.h"
#include "sim/scene_loader.h"

namespace mbl::app {

namespace {

std::string Exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double ParseExact(const mcap::KeyValues& meta, const std::string& key, const std::string& file) {
  const auto it = meta.find(key);
  double v = 0;
  if (it == meta.end() ||
      std::from_chars(it->second.data(), it->second.data() + it->second.size(), v).ec != std::errc()) {
    throw InputError({file, 0, 0}, "recording metadata mbl.run lacks a numeric '" + key + "'");
  }
  return v;
}

/// A file's text: built-in files by their path after "builtin:", others from disk.
std::optional<std::string> ReadRunFile(const std::string& name) {
  if (name.starts_with(kBuiltinPrefix)) {
    if (const auto text = BuiltinFileNamed(name)) return std::string(*text);
    return std::nullopt;
  }
  std::ifstream in(name, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Required(const std::optional<std::string>& text, const std::string& name) {
  if (!text) throw InputError({name, 0, 0}, "cannot read file to attach it to the recording");
  return *text;
}

}  // namespace

RunRecorder::RunRecorder(const std::string& path, const SceneArgs& scene, const WorldModel& world,
                         const RunOptions& options, const record::RecorderOptions& recorder)
    : path_(path),
      recorder_(
          [&]() -> const std::string& {
            if (options.controller != "rules") {
              throw InputError({"--record", 0, 0},
                               "only the rules controller is recorded (got --controller " + options.controller + ")");
            }
            // Replays start from nothing: not yet from a loaded map.
            if (!options.map_in.empty())
              throw InputError({"--record", 0, 0}, "a run that starts from --map-in is not recorded yet");
            return path;
          }(),
          [&] {
            // A real robot's images have no view or render: kept as sensed, JPEG.
            record::RecorderOptions o = recorder;
            if (!options.robot.empty() &&
                (o.camera == record::CameraFormat::kView || o.camera == record::CameraFormat::kRender))
              o.camera = record::CameraFormat::kJpeg;
            return o;
          }()) {
  // Everything needed to run again: the scene's files under their own names, the robot file,
  // the rule table and config, and the run's settings.
  std::vector<std::string> attached;
  for (const std::string& file : world.files) {
    if (std::find(attached.begin(), attached.end(), file) != attached.end()) continue;
    recorder_.Attach(file, "text/plain", Required(ReadRunFile(file), file));
    attached.push_back(file);
  }
  const std::string robot = world.robot.source;
  if (!robot.empty() && std::find(attached.begin(), attached.end(), robot) == attached.end()) {
    if (const auto text = ReadRunFile(robot)) recorder_.Attach(robot, "text/plain", *text);
  }
  const ModuleType& type = RunModuleType(options);
  // The navigation modules read tables/navigation.yaml when no --config is given; other modules
  // have settings of their own only when --config names them.
  const bool navigation = type.vocabulary == "navigation";
  const std::string rules_name = options.rules.empty() ? type.rules : options.rules;
  const std::string config_name =
      options.config.empty() && navigation ? std::string(kBuiltinPrefix) + "tables/navigation.yaml" : options.config;
  recorder_.Attach(kRulesAttachment, "text/plain", Required(ReadRunFile(rules_name), rules_name));
  const std::string config_text = config_name.empty() ? "" : Required(ReadRunFile(config_name), config_name);
  if (!config_name.empty()) recorder_.Attach(kConfigAttachment, "application/yaml", config_text);
  const std::string qtable_name = options.driver == "learned" ? DriverTableName(options) : "";
  if (!qtable_name.empty()) {
    recorder_.Attach(kQTableAttachment, "application/octet-stream", Required(ReadRunFile(qtable_name), qtable_name));
  }
  if (!options.recipe.empty()) {
    recorder_.Attach(kRecipeAttachment, "application/yaml", Required(ReadRunFile(options.recipe), options.recipe));
  }

  // For `mbl why`: the rules and monitors by index and slot.
  const RuleTable table = LoadModuleTable(type, options.rules);
  nlohmann::json rules = nlohmann::json::array();
  for (int r = 0; r < table.size(); ++r) {
    rules.push_back({{"index", r},
                     {"action", table.rule(r).action},
                     {"level", table.rule(r).level},
                     {"line", table.line_of(r)},
                     {"text", FormatRule(table.rule(r))}});
  }
  recorder_.Attach(kRulesJsonAttachment, "application/json", rules.dump());
  recorder_.Attach(kMonitorsJsonAttachment, "application/json", MonitorsToJson(table.schema()).dump());

  // (From the attached text: the file is read once, and the flag is the attached config's.)
  const bool correct_drift =
      options.correct_drift.value_or(navigation && ParseNavConfig(config_text, config_name).correct_drift);
  recorder_.Meta(std::string(record::kRunMetadata), {{"mbl_version", MBL_VERSION},
                                                     {"seed", std::to_string(options.seed)},
                                                     {"time_limit_s", Exact(options.time_limit)},
                                                     {"controller", options.controller},
                                                     {"module", type.name},
                                                     {"driver", options.driver},
                                                     {"qtable", qtable_name},
                                                     {"camera_latency_s", Exact(options.camera_latency)},
                                                     {"noise", options.noise},
                                                     {"noise_scale", Exact(options.noise_scale)},
                                                     {"correct_drift", correct_drift ? "true" : "false"},
                                                     {"scene", world.files.empty() ? "" : world.files.front()},
                                                     {"scene_arg", scene.scene},
                                                     {"cell_size_m", Exact(scene.cell_size)},
                                                     {"sim_root", scene.sim_root},
                                                     {"goal", scene.goal},
                                                     {"rules", rules_name},
                                                     {"config", config_name},
                                                     {"recipe", options.recipe},
                                                     {"robot", options.robot.empty() ? "sim" : options.robot},
                                                     {"robot_file", world.robot.source}});
}

void RunRecorder::Observe(const record::Frame& frame) {
  // Headers over the tick's pixels (no copy); the recorder copies what it keeps.
  const auto mat = [](const record::PixelView& v, int type) {
    return v.empty() ? cv::Mat() : cv::Mat(v.height, v.width, type, const_cast<uint8_t*>(v.data));
  };
  const cv::Mat camera = mat(frame.camera_pixels, CV_8UC3), edges = mat(frame.edge_pixels, CV_8UC1);
  recorder_.Write(frame, camera.empty() ? nullptr : &camera, edges.empty() ? nullptr : &edges);
}

void RunRecorder::Close() { recorder_.Close(); }

std::unique_ptr<RunRecorder> RecordRun(SceneRun& run, const std::string& path, const SceneArgs& scene,
                                       const WorldModel& world, const RunOptions& options,
                                       const record::RecorderOptions& recorder_options) {
  if (path.empty()) return nullptr;
  // `why` and replays read one table.
  if (const std::vector<std::string> others = run.OtherVocabularies(); !others.empty()) {
    throw InputError({"--record", 0, 0}, "the plan's steps read tables of two vocabularies (" +
                                             RunModuleType(options).vocabulary + ", " + others.front() +
                                             "): such a plan is not recorded yet");
  }
  // Over ROS 2 the robot is the profile's (its .robi is attached), whatever the scene's.
  WorldModel ros2_world;
  if (run.Ros2()) {
    ros2_world = world;
    ros2_world.robot = run.Spec();
  }
  auto recorder =
      std::make_unique<RunRecorder>(path, scene, run.Ros2() ? ros2_world : world, options, recorder_options);
  run.GetRunner().AddObserver(recorder->Observer());
  return recorder;
}

namespace {

const mcap::KeyValues& RunMetadata(const mcap::McapReader& reader, std::optional<mcap::Metadata>& storage) {
  storage = reader.FindMetadata(record::kRunMetadata);
  if (!storage) throw InputError({reader.Name(), 0, 0}, "not an MBL run recording (no mbl.run metadata)");
  return storage->metadata;
}

std::string Get(const mcap::KeyValues& m, const std::string& key, const std::string& file) {
  const auto it = m.find(key);
  if (it == m.end()) throw InputError({file, 0, 0}, "recording metadata mbl.run lacks '" + key + "'");
  return it->second;
}

}  // namespace

WorldModel LoadRecordedWorld(const mcap::McapReader& reader) {
  const std::string& file = reader.Name();
  std::optional<mcap::Metadata> storage;
  const mcap::KeyValues& m = RunMetadata(reader, storage);
  std::map<std::string, std::string> files;
  for (mcap::Attachment& a : reader.Attachments()) files[a.name] = std::move(a.data);
  const FileReader read = [&files](const std::string& path) -> std::optional<std::string> {
    const auto it = files.find(path);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
  SceneArgs scene;
  scene.scene = Get(m, "scene_arg", file);
  scene.cell_size = ParseExact(m, "cell_size_m", file);
  scene.sim_root = Get(m, "sim_root", file);
  scene.goal = Get(m, "goal", file);
  const SceneOptions options = ToSceneOptions(scene);
  const std::string scene_name = Get(m, "scene", file);
  if (scene_name.empty() && m.count("robot") && m.at("robot") != "sim") {
    // A ROS 2 robot's run without a scene: no walls, the robot of its profile.
    WorldModel world;
    world.name = m.at("robot");
    const std::string robot_file = m.count("robot_file") ? m.at("robot_file") : "";
    const auto robi = read(robot_file);
    if (!robi) throw InputError({file, 0, 0}, "the robot file '" + robot_file + "' is not attached");
    world.robot = ParseRobi(*robi, robot_file);
    return world;
  }
  const auto text = read(scene_name);
  if (!text) throw InputError({file, 0, 0}, "the scene file '" + scene_name + "' is not attached");
  // As mbl::LoadScene does after parsing (keep in step with sim/scene_loader.cc).
  WorldModel world = ParseScene(*text, scene_name, options, read);
  world.files.insert(world.files.begin(), scene_name);
  if (world.robot.source.empty()) world.robot = *BuiltinRobot("S4Y");
  if (options.goal) AddGoalCan(world, {options.goal->x, options.goal->y, 0});
  return world;
}

std::string RecordedModule(const mcap::KeyValues& run_metadata) {
  const auto it = run_metadata.find("module");
  return it == run_metadata.end() ? "find_goal" : it->second;
}

namespace {

/// The camera noise profile of a recording's simulated run (lighting included).
CameraNoise RecordedNoiseProfile(const mcap::McapReader& reader, const WorldModel& world) {
  std::optional<mcap::Metadata> storage;
  const mcap::KeyValues& m = RunMetadata(reader, storage);
  RunOptions o;
  o.noise = m.count("noise") ? m.at("noise") : "ideal";
  if (m.count("noise_scale")) o.noise_scale = ParseExact(m, "noise_scale", reader.Name());
  return RunNoise(o.noise, o.noise_scale, world.noise, reader.Name() + " (metadata mbl.run noise)").camera;
}

std::optional<CameraNoiseModel> ActiveNoise(const CameraNoise& profile, const CameraSpec& camera) {
  CameraNoiseModel model(profile, camera.width, camera.height, CameraModel::FocalLength(camera));
  if (!model.Active()) return std::nullopt;
  return model;
}

}  // namespace

std::optional<CameraNoiseModel> RecordedCameraNoise(const mcap::McapReader& reader) {
  if (!reader.FindChannel(record::kCameraRenderTopic)) return std::nullopt;
  const WorldModel world = LoadRecordedWorld(reader);
  if (!world.robot.camera) return std::nullopt;
  return ActiveNoise(RecordedNoiseProfile(reader, world), *world.robot.camera);
}

std::unique_ptr<RecordedCamera> RecordedCamera::Open(const mcap::McapReader& reader) {
  WorldModel world = LoadRecordedWorld(reader);
  if (!world.robot.camera) return nullptr;
  return std::unique_ptr<RecordedCamera>(new RecordedCamera(reader, std::move(world)));
}

// As SimRobot renders a frame (keep in step with sim/sim_robot.cc): the scene's walls and floor,
// the lighting of the run's noise profile, its noise on the render.
RecordedCamera::RecordedCamera(const mcap::McapReader& reader, WorldModel world)
    : name_(reader.Name()),
      world_(std::move(world)),
      caster_(world_.walls),
      renderer_(*world_.robot.camera),
      vision_(*world_.robot.camera),
      objects_(world_.objects) {
  const CameraNoise profile = RecordedNoiseProfile(reader, world_);
  renderer_.SetLighting(profile.lighting, profile.light_spacing);
  noise_ = ActiveNoise(profile, *world_.robot.camera);
}

bool RecordedCamera::Remake(const record::Frame& frame) {
  edges_ = false;
  if (!frame.camera || !frame.camera->view) return false;
  const record::FrameCamera& c = *frame.camera;
  const std::string where = name_ + " (frame " + std::to_string(frame.index) + ")";
  const CameraSpec& spec = *world_.robot.camera;
  if (c.width != spec.width || c.height != spec.height) {
    throw InputError({where, 0, 0}, "the camera image is " + std::to_string(c.width) + " x " +
                                        std::to_string(c.height) + " px, the recorded robot's " +
                                        std::to_string(spec.width) + " x " + std::to_string(spec.height));
  }
  if (c.objects.size() != objects_.size()) {
    throw InputError({where, 0, 0}, "the camera saw " + std::to_string(c.objects.size()) +
                                        " objects, the recorded scene has " + std::to_string(objects_.size()));
  }
  // Bounded before they reach the renderer: finite, within a km of the origin, and a tilt it can
  // render (|tilt| + vfov / 2 < 90 degrees).
  const auto near = [](double v) { return std::isfinite(v) && std::abs(v) <= 1e3; };
  const CameraView& v = *c.view;
  const double half_vfov = std::atan(0.5 * spec.height / CameraModel::FocalLength(spec));
  if (!near(v.position.x) || !near(v.position.y) || !(v.height >= 0 && v.height <= 10) || !near(v.yaw) ||
      !(std::abs(v.tilt) + half_vfov < 1.55)) {
    throw InputError({where, 0, 0},
                     "expected a camera view within 1 km, at most 10 m up, its tilt within the "
                     "renderer's reach");
  }
  for (size_t i = 0; i < objects_.size(); ++i) {
    const Pose2& p = c.objects[i];
    if (!near(p.x) || !near(p.y) || !near(p.theta)) {
      throw InputError({where, 0, 0}, "expected object " + std::to_string(i) + "'s pose within 1 km");
    }
    objects_[i].pose = p;
  }
  const Rgb floor = world_.floor_colour;
  if (noise_ && c.noise) {
    renderer_.Render(caster_, objects_, *c.view, floor, render_);
    try {
      noise_->Apply(*c.noise, render_, pixels_);
    } catch (const std::invalid_argument& e) {
      throw InputError({where, 0, 0}, std::string("bad camera noise draws: ") + e.what());
    }
  } else {
    renderer_.Render(caster_, objects_, *c.view, floor, pixels_);
  }
  // The edges as a navigation goal-module's vision finds them (default settings, as it has).
  if (c.edges) {
    vision_.Process(CameraFrame{c.time, c.index, c.pan, c.tilt, pixels_, {}, {}, {}, {}});
    edges_ = !vision_.Edges().empty();
  }
  return true;
}

RecordedRun LoadRecordedRun(const mcap::McapReader& reader, const std::string& work_dir) {
  const std::string& file = reader.Name();
  std::optional<mcap::Metadata> storage;
  const mcap::KeyValues& m = RunMetadata(reader, storage);
  if (m.count("robot") && m.at("robot") != "sim") {
    throw InputError({file, 0, 0}, "recorded on a ROS 2 robot (" + m.at("robot") +
                                       "): there is nothing to simulate again; mbl why and mbl path read it");
  }
  RecordedRun run;
  run.world = LoadRecordedWorld(reader);
  RunOptions& o = run.options;
  const std::string seed = Get(m, "seed", file);
  if (std::from_chars(seed.data(), seed.data() + seed.size(), o.seed).ec != std::errc()) {
    throw InputError({file, 0, 0}, "recording metadata mbl.run has a bad seed '" + seed + "'");
  }
  o.time_limit = ParseExact(m, "time_limit_s", file);
  o.controller = Get(m, "controller", file);
  o.driver = m.count("driver") ? m.at("driver") : "cautious";
  if (m.count("camera_latency_s"))
    o.camera_latency = ParseExact(m, "camera_latency_s", file);  // (0 before it was kept)
  o.noise = m.count("noise") ? m.at("noise") : "ideal";          // (ideal before noise existed)
  // (No Localizer before it was kept.)
  const std::string drift = m.count("correct_drift") ? m.at("correct_drift") : "false";
  if (drift != "true" && drift != "false")
    throw InputError({file, 0, 0}, "recording metadata mbl.run has a bad correct_drift '" + drift + "'");
  o.correct_drift = drift == "true";
  if (m.count("noise_scale")) o.noise_scale = ParseExact(m, "noise_scale", file);
  (void)RunNoise(o.noise, o.noise_scale, {}, file + " (metadata mbl.run noise)");
  o.module = RecordedModule(m);
  const ModuleType& type = FindModuleType(o.module, file + " (metadata mbl.run module)");
  std::vector<std::pair<const char*, std::string*>> files = {{kRulesAttachment, &o.rules}};
  if (!m.count("config") || !m.at("config").empty()) files.emplace_back(kConfigAttachment, &o.config);
  if (m.count("qtable") && !m.at("qtable").empty()) files.emplace_back(kQTableAttachment, &o.qtable);
  if (m.count("recipe") && !m.at("recipe").empty()) files.emplace_back(kRecipeAttachment, &o.recipe);
  for (const auto& [attachment, target] : files) {
    const auto a = reader.FindAttachment(attachment);
    if (!a) throw InputError({file, 0, 0}, std::string("the recording has no ") + attachment + " attachment");
    // Checked here, so an error names the recording and the attachment, not the copy below.
    const std::string name = file + " (attachment " + attachment + ")";
    if (FindInvalidUtf8(a->data)) throw InputError({name, 0, 0}, "invalid UTF-8");
    if (target == &o.rules) {
      (void)RuleTable::Parse(a->data, name, CurrentRegistry().FindVocabulary(type.vocabulary)->vocabulary);
    }
    if (target == &o.config && type.vocabulary == "navigation") (void)ParseNavConfig(a->data, name);
    if (target == &o.qtable) (void)learn::ParseQTable(a->data, name);
    if (target == &o.recipe) (void)ParseRecipe(a->data, name);
    *target = work_dir + "/" + attachment;
    std::ofstream out(*target, std::ios::binary);
    out << a->data;
    if (!out) throw InputError({*target, 0, 0}, "cannot write");
  }
  return run;
}

}  // namespace mbl::app
