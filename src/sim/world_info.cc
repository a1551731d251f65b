#include "sim/world_info.h"

#include <algorithm>
#include <cmath>

namespace mbl {
namespace {

// Rounds away binary noise (0.36 * 3 = 1.0799999999999998) so JSON shows 1.08.
double Round(double v) { return std::round(v * 1e9) / 1e9; }
double Deg(double rad) { return Round(RadToDeg(rad)); }
nlohmann::json Xy(Vec2 p) { return {Round(p.x), Round(p.y)}; }
nlohmann::json Colour(const Rgb& c) { return {c[0], c[1], c[2]}; }

}  // namespace

Bounds WorldBounds(const WorldModel& world) {
  Bounds b{{world.start.x, world.start.y}, {world.start.x, world.start.y}};
  auto grow = [&](Vec2 p, double r) {
    b.min = {std::min(b.min.x, p.x - r), std::min(b.min.y, p.y - r)};
    b.max = {std::max(b.max.x, p.x + r), std::max(b.max.y, p.y + r)};
  };
  grow(world.start.Position(), world.robot.diameter / 2);
  for (const Wall& w : world.walls) {
    grow(w.a, w.thickness / 2);
    grow(w.b, w.thickness / 2);
  }
  for (const WorldObject& o : world.objects)
    grow(o.pose.Position(), o.radius * (o.kind == ObjectKind::kBox ? std::sqrt(2.0) : 1.0));
  for (const Vec2& g : world.goals) grow(g, 0);
  return b;
}

double TotalWallLength(const WorldModel& world) {
  double total = 0;
  for (const Wall& w : world.walls) total += Norm(w.b - w.a);
  return total;
}

nlohmann::json RobotToJson(const RobotSpec& r) {
  nlohmann::json psds = nlohmann::json::array();
  for (const PsdSpec& p : r.psds) {
    psds.push_back({{"name", p.name},
                    {"id", p.id},
                    {"position_m", {Round(p.position.x), Round(p.position.y), Round(p.position.z)}},
                    {"angle_deg", Deg(p.angle)},
                    {"min_range_m", Round(p.min_range)},
                    {"max_range_m", Round(p.max_range)}});
  }
  nlohmann::json camera = nullptr;
  if (r.camera) {
    const CameraSpec& c = *r.camera;
    camera = {{"position_m", {Round(c.position.x), Round(c.position.y), Round(c.position.z)}},
              {"pan_deg", Deg(c.pan)},
              {"tilt_deg", Deg(c.tilt)},
              {"pan_servo", c.pan_servo},
              {"pan_range_deg", {Deg(c.pan_min), Deg(c.pan_max)}},
              {"tilt_servo", c.tilt_servo},
              {"tilt_range_deg", {Deg(c.tilt_min), Deg(c.tilt_max)}},
              {"pan_speed_deg_s", Deg(c.pan_speed)},
              {"width_px", c.width},
              {"height_px", c.height},
              {"hfov_deg", Deg(c.hfov)},
              {"frame_rate_hz", c.frame_rate}};
  }
  return {{"name", r.name},
          {"source", r.source},
          {"diameter_m", Round(r.diameter)},
          {"max_speed_m_s", Round(r.max_speed)},
          {"max_turn_deg_s", Deg(r.max_turn)},
          {"max_accel_m_s2", Round(r.max_accel)},
          {"max_turn_accel_deg_s2", Deg(r.max_turn_accel)},
          {"mass_kg", r.mass},
          {"drive", r.drive},
          {"psds", psds},
          {"camera", camera},
          {"wheel",
           {{"diameter_m", Round(r.wheel.diameter)},
            {"max_rate_deg_s", Deg(r.wheel.max_rate)},
            {"ticks_per_rev", r.wheel.ticks_per_rev},
            {"base_m", Round(r.wheel.base)}}}};
}

nlohmann::json WorldToJson(const WorldModel& world) {
  nlohmann::json walls = nlohmann::json::array();
  for (const Wall& w : world.walls) {
    walls.push_back({{"a", Xy(w.a)},
                     {"b", Xy(w.b)},
                     {"thickness_m", Round(w.thickness)},
                     {"height_m", Round(w.height)},
                     {"colour", Colour(w.colour)}});
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const WorldObject& o : world.objects) {
    objects.push_back({{"kind", ObjectKindName(o.kind)},
                       {"x", Round(o.pose.x)},
                       {"y", Round(o.pose.y)},
                       {"heading_deg", Deg(o.pose.theta)},
                       {"radius_m", Round(o.radius)},
                       {"height_m", Round(o.height)},
                       {"mass_kg", o.mass},
                       {"friction", o.friction},
                       {"colour", Colour(o.colour)},
                       {"model", o.model}});
  }
  nlohmann::json goals = nlohmann::json::array();
  for (const Vec2& g : world.goals) goals.push_back({{"x", Round(g.x)}, {"y", Round(g.y)}});
  nlohmann::json warnings = nlohmann::json::array();
  for (const LoadWarning& w : world.warnings) {
    warnings.push_back({{"file", w.file}, {"line", w.line}, {"column", w.column}, {"message", w.message}});
  }
  const Bounds b = WorldBounds(world);
  return {
      {"name", world.name},
      {"files", world.files},
      {"width_m", Round(world.width)},
      {"height_m", Round(world.height)},
      {"floor_colour", Colour(world.floor_colour)},
      {"bounding_box",
       {{"min_x", Round(b.min.x)}, {"min_y", Round(b.min.y)}, {"max_x", Round(b.max.x)}, {"max_y", Round(b.max.y)}}},
      {"wall_count", world.walls.size()},
      {"total_wall_length_m", Round(TotalWallLength(world))},
      {"walls", walls},
      {"objects", objects},
      {"goals", goals},
      {"target", world.target ? nlohmann::json{{"x", Round(world.target->centre.x)},
                                               {"y", Round(world.target->centre.y)},
                                               {"radius_m", Round(world.target->radius)}}
                              : nlohmann::json(nullptr)},
      {"start", {{"x", Round(world.start.x)}, {"y", Round(world.start.y)}, {"heading_deg", Deg(world.start.theta)}}},
      {"robot", RobotToJson(world.robot)},
      {"warnings", warnings}};
}

}  // namespace mbl
