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
#include "sim/sim_robot.h"

namespace mbl::app {
namespace {

// `image` is grey or RGB.
void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  WritePngFile(path.string(), {image.data, image.cols, image.rows, image.channels(), image.step});
}

void Tick(SimRobot& robot, Perception& perception, const Command& command) {
  robot.Act(command);
  const SensorData data = robot.Sense();
  perception.Update(data);
}

// Looks left, right and back to the centre, feeding Perception every tick: with the pan servo,
// or by turning the robot itself (then the map's memory carries what was seen).
void TurnScan(SimRobot& robot, Perception& perception) {
  const CameraSpec& cam = *robot.Spec().camera;
  const double swing = cam.hfov;
  constexpr int kLimit = 500;  // ticks per look
  constexpr int kSettle = 10;  // ticks at each target: at least one new frame (10 Hz, 20 ms ticks)
  if (cam.pan_servo) {
    for (double target : {cam.pan + swing, cam.pan - swing, cam.pan}) {
      const Command look{0, 0, std::clamp(target, cam.pan_min, cam.pan_max)};
      for (int i = 0; i < kLimit && std::abs(robot.CameraPan() - *look.camera_pan) > DegToRad(0.5); ++i) {
        Tick(robot, perception, look);
      }
      for (int i = 0; i < kSettle; ++i) Tick(robot, perception, look);
    }
    return;
  }
  const double start = perception.Odometry().theta;
  for (double target : {start + swing, start - swing, start}) {
    for (int i = 0; i < kLimit; ++i) {
      const double error = WrapAngle(target - perception.Odometry().theta);
      if (std::abs(error) < DegToRad(0.5)) break;
      Tick(robot, perception, {0, std::clamp(4.0 * error, -1.5, 1.5), {}});
    }
    for (int i = 0; i < kSettle; ++i) Tick(robot, perception, {});
  }
}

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
    perception.Update(robot.Sense());
    if (o->turn_scan) TurnScan(robot, perception);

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
