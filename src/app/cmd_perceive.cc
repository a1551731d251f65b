// `mbl perceive [SCENE] --pose X,Y,DEG [--pan DEG] [--turn-scan] [--json] -o DIR`: what the robot
// perceives at a pose (simulated sensors -> Perception): DIR/map.png (the spatial map in the
// dissertation's colours), DIR/camera.png, DIR/edges.png, DIR/goal.png and, with --json,
// DIR/map.json (the per-bin arrays and the goal observation).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/commands.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "core/png.h"
#include "perception/map_image.h"
#include "perception/perception.h"
#include "run/runner.h"
#include "sim/sim_robot.h"

namespace mbl::app {
namespace {

// `image` is grey or RGB.
void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  WritePngFile(path.string(), {image.data, image.cols, image.rows, image.channels(), image.step});
}

// Perceives every tick; with `scan`, looks left, right and back to the centre first: with the
// pan servo, or by turning the robot itself (then the map's memory carries what was seen).
class LookAround final : public GoalModule {
 public:
  LookAround(Perception& perception, bool scan) : perception_(perception), scan_(scan) {}
  const std::string& Name() const override { return name_; }
  ModuleStatus Status() const override { return status_; }
  FailReason Reason() const override { return FailReason::kNone; }
  void Abort() override { status_ = ModuleStatus::kFailed; }

  Command Tick(const SensorData& data) override {
    perception_.Update(data);
    if (!started_) {
      started_ = true;
      start_ = perception_.Odometry().theta;
      if (!scan_) look_ = 3;
    }
    for (; look_ < 3; ++look_) {
      if (const std::optional<Command> command = Look(data)) return *command;
      ticks_ = settled_ = 0;
    }
    status_ = ModuleStatus::kSucceeded;
    return Command{};
  }

 private:
  // The command of this tick of look number `look_` (left, right, centre); nullopt when it is done.
  std::optional<Command> Look(const SensorData& data) {
    const CameraSpec& cam = *perception_.Spec().camera;
    const double offset = look_ == 0 ? cam.hfov : look_ == 1 ? -cam.hfov : 0;
    Command command;  // settling: stand still (and keep the camera where it was sent)
    bool there = true;
    if (cam.pan_servo) {
      command.camera_pan = std::clamp(cam.pan + offset, cam.pan_min, cam.pan_max);
      there = std::abs(data.camera_pan - *command.camera_pan) <= DegToRad(0.5);
    } else {
      const double error = WrapAngle(start_ + offset - perception_.Odometry().theta);
      there = std::abs(error) < DegToRad(0.5);
      if (!there) command.omega = std::clamp(4.0 * error, -1.5, 1.5);
    }
    if (!there && ticks_ < kLimit) {
      ++ticks_;
      return command;
    }
    command.omega = 0;
    if (settled_ < kSettle) {
      ++settled_;
      return command;
    }
    return std::nullopt;
  }

  static constexpr int kLimit = 500;  // ticks per look
  static constexpr int kSettle = 10;  // ticks at each target: at least one new frame (10 Hz, 20 ms ticks)
  std::string name_ = "look_around";
  Perception& perception_;
  bool scan_;
  bool started_ = false;
  double start_ = 0;  // rad, odometry heading when the scan began
  int look_ = 0, ticks_ = 0, settled_ = 0;
  ModuleStatus status_ = ModuleStatus::kRunning;
};

nlohmann::json MapJson(const Perception& perception) {
  const SpatialMap& map = perception.Map();
  nlohmann::json boundary = nlohmann::json::array(), source = nlohmann::json::array();
  for (int b = 0; b < kBins; ++b) {
    boundary.push_back(map.BoundaryMm(b));
    source.push_back(static_cast<int>(map.Sources()[static_cast<size_t>(b)]));
  }
  nlohmann::json areas = nlohmann::json::array();
  for (Side side : {Side::kLeft, Side::kAhead, Side::kRight}) {
    if (auto a = map.Interest(side)) {
      areas.push_back({{"side", SideName(side)},
                       {"bearing_deg", RadToDeg(a->bearing)},
                       {"size_deg", a->size},
                       {"distance_m", a->distance}});
    }
  }
  std::array<Sector, 64> sectors;
  const size_t n = map.UnknownSectors(sectors);
  nlohmann::json unknown_sectors = nlohmann::json::array();
  for (size_t i = 0; i < std::min(n, sectors.size()); ++i) {
    unknown_sectors.push_back({RadToDeg(sectors[i].from), RadToDeg(sectors[i].to)});
  }
  const GoalObservation& g = perception.Goal();
  nlohmann::json goal = {{"visible", g.visible}, {"pixels", g.pixels}, {"time", g.time}};
  if (g.visible) {
    goal["side"] = SideName(g.side);
    goal["bearing_deg"] = RadToDeg(g.bearing);
    goal["width_deg"] = RadToDeg(g.width);
    goal["distance_m"] = g.distance ? nlohmann::json(*g.distance) : nlohmann::json(nullptr);
  }
  const Pose2& odo = perception.Odometry();
  return {{"bins", "bin i is i degrees anticlockwise from the robot's heading (0 ahead, 90 left, 270 right)"},
          {"nothing_mm", kNothingMm},
          {"sources", {"none", "camera", "psd", "camera_free", "psd_free"}},
          {"awareness_mm", map.Config().awareness_mm},
          {"odometry", {{"x", odo.x}, {"y", odo.y}, {"theta_deg", RadToDeg(odo.theta)}}},
          {"boundary_mm", boundary},
          {"source", source},
          {"range_mm", map.RangeMm()},
          {"age_mm", map.AgeMm()},
          {"accessible_mm", map.AccessibleMm()},
          {"interest", map.InterestMm()},
          {"unknown", map.UnknownBins()},
          {"areas_of_interest", areas},
          {"unknown_sectors_deg", unknown_sectors},
          {"goal", goal}};
}

}  // namespace

void AddPerceiveCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("perceive", "Sense at a pose and write the spatial map, edge and goal images (and JSON)");
  auto args = AddSceneArgs(*cmd);
  struct Options {
    std::string pose, out;
    std::optional<double> pan;
    bool turn_scan = false, json = false;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--pose", o->pose, "Robot pose X,Y,DEG (m, m, degrees anticlockwise from +x)")->required();
  cmd->add_option("--pan", o->pan, "Camera pan in degrees (anticlockwise; default: the robot's)");
  cmd->add_flag("--turn-scan", o->turn_scan, "Also look left and right (pan servo, else turning the robot)");
  cmd->add_flag("--json", o->json, "Also write DIR/map.json with the per-bin arrays and the goal");
  cmd->add_option("-o,--output", o->out, "Directory to write into (created)")->required();
  cmd->callback([args, o] {
    const Pose2 pose = ParsePose(o->pose, "--pose");
    WorldModel world = LoadScene(*args);
    if (!world.robot.camera) throw InputError({world.robot.source, 0, 0}, "the robot has no camera");
    if (o->pan) world.robot.camera->pan = WrapDegrees(*o->pan);
    SimRobotOptions options;
    options.start = pose;
    SimRobot robot(world, options);
    Perception perception(world.robot);
    LookAround look(perception, o->turn_scan);
    Runner(robot, look).Run();

    const std::filesystem::path dir(o->out);
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw InputError({o->out, 0, 0}, "cannot create directory: " + ec.message());
    const Vision& vision = *perception.Camera();
    MapImageOptions draw;
    draw.robot_radius = world.robot.diameter / 2;
    const double awareness = perception.Map().Config().awareness_mm / 1000.0;
    cv::Mat map = DrawMap(perception.Map(), perception.Trail(), perception.Odometry(),
                          FloorFootprint(vision.Camera(), awareness), draw);
    cv::cvtColor(map, map, cv::COLOR_BGR2RGB);
    WritePng(dir / "map.png", map);
    WritePng(dir / "camera.png", vision.Raw());
    WritePng(dir / "edges.png", vision.Edges());
    WritePng(dir / "goal.png", vision.GoalMask());
    if (o->json) {
      std::ofstream out(dir / "map.json");
      out << MapJson(perception).dump(1) << "\n";
      if (!out) throw InputError({(dir / "map.json").string(), 0, 0}, "cannot write file");
    }
    const GoalObservation& goal = perception.Goal();
    std::cout << "wrote " << dir.string() << "/{map,camera,edges,goal}.png" << (o->json ? " and map.json" : "")
              << "; goal " << (goal.visible ? std::string("visible ") + SideName(goal.side) : "not visible") << "\n";
  });
}

}  // namespace mbl::app
