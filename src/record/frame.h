#pragma once
// Frame: everything that happened in one control tick, as recorded (DESIGN.md section 2). The
// navigation run fills it (src/app/record_run.cc); here it only knows core, robot and
// perception types. Serialised as compact JSON on the /frame channel (the map on /map, images on
// /camera/render or /camera, and /edges); the text is deterministic, so equal frames give equal bytes and a replay
// compares bytes. Doubles are written in the shortest form that reads back to the same bits.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/monitor.h"
#include "core/selector.h"
#include "perception/spatial_map.h"
#include "robot/geometry.h"
#include "robot/sensor_data.h"

namespace mbl::record {

/// The interim goal (nav's InterimGoal, without a dependency on nav).
struct FrameGoal {
  std::string kind = "none";  ///< none | heading | point
  double heading = 0;         ///< rad, odometry frame
  Vec2 point;                 ///< m, odometry frame
  std::string action;         ///< the action that set it
  double set_time = 0;        ///< s
  double speed = 1;           ///< fraction of the driver's speed
};

/// The radial spatial map's per-bin arrays.
struct FrameMap {
  Bins<int32_t> range_mm{};       ///< mm, kNothingMm when nothing
  Bins<uint8_t> source{};         ///< Source values
  Bins<int32_t> age_mm{};         ///< mm of motion since sensed
  Bins<int32_t> accessible_mm{};  ///< mm
  Bins<int32_t> interest_mm{};    ///< mm, 0 = none
  Bins<uint8_t> unknown{};        ///< 1 = unknown
};

/// A camera frame's metadata (the image itself goes to /camera).
struct FrameCamera {
  double time = 0;     ///< s
  uint64_t index = 0;  ///< frame counter
  double pan = 0;      ///< rad
  double tilt = 0;     ///< rad
  int width = 0;       ///< px
  int height = 0;      ///< px
  /// A simulated camera's noise draws for this frame (CameraFrame::noise): applied to the render
  /// on /camera/render, they give the pixels the robot saw
  std::optional<CameraNoiseDraws> noise;
  /// A simulated frame's true view, and the true poses of the scene's objects (in its order)
  /// when it was taken (CameraFrame::view, objects): with the scene they make the render again.
  std::optional<CameraView> view;
  std::vector<Pose2> objects;
  /// The goal-module found edges in this frame (Frame::edge_pixels; /edges, or found again in
  /// the pixels made from the view)
  bool edges = false;
};

/// An image's pixels, seen (not owned) by observers during a tick.
struct PixelView {
  int width = 0;                  ///< px
  int height = 0;                 ///< px
  int channels = 0;               ///< 3: rgb8, 1: mono8
  const uint8_t* data = nullptr;  ///< width * height * channels bytes, rows top down
  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
};

struct Frame {
  uint64_t index = 0;                 ///< control tick number, 0 first
  double time = 0;                    ///< s, simulated
  Pose2 true_pose;                    ///< m, rad: ground truth after the tick's command
  Pose2 odometry;                     ///< m, rad: the wheel odometry (SensorData::odometry)
  Pose2 belief;                       ///< m, rad: the pose the controller believes (odometry corrected
                                      ///< against its map; the odometry when it corrects nothing)
  std::vector<Pose2> objects;         ///< m, rad: the true poses of the scene's objects, in its order (GroundTruth)
  std::vector<PsdReading> psd;        ///< as sensed
  double camera_pan = 0;              ///< rad, servo angle
  int64_t ticks_left = 0;             ///< encoder ticks
  int64_t ticks_right = 0;            ///< encoder ticks
  std::optional<FrameCamera> camera;  ///< set on ticks where a new frame arrived
  FrameMap map;
  bool interest = false;           ///< an area of interest is visible (the thread's colour)
  GoalObservation goal;            ///< the red goal as last seen
  std::vector<uint64_t> bools;     ///< monitor booleans, bit k of word w = boolean slot 64 w + k
  int bool_count = 0;              ///< boolean slots (0: every bit of `bools`)
  std::vector<float> scalars;      ///< monitor scalars per scalar slot
  Decision decision;               ///< every rule's status, weight, probability; draw; choice
  std::string action;              ///< the chosen rule's action ("-" when none)
  bool effect = true;              ///< the action did something (false e.g. FL with no area on the left)
  FrameGoal interim;               ///< the interim goal after the action
  Command command;                 ///< what the driver sent
  std::string status = "running";  ///< goal-module status
  std::string reason = "none";     ///< goal-module failure reason
  std::string module;              ///< the goal-module in control (in a plan: the current step's)

  // The tick's images, for observers that write or show them; valid only while the observers
  // are called, and not serialised (the recorder writes them to /camera or /camera/render, and
  // /edges).
  PixelView camera_pixels;  ///< the new camera frame (rgb8), on ticks with `camera`
  PixelView edge_pixels;    ///< its edge image (mono8), when the goal-module made one
  /// A simulated frame's noise-free render (CameraFrame::render): shared, so the recorder keeps
  /// it without copying.
  std::shared_ptr<const Image> camera_render;
};

/// The /frame message text (without the map).
void FrameToJson(const Frame& frame, std::string& out);
/// The /map message text: a foxglove.LaserScan (ranges in m, intensities = source) with the
/// other bins as extra fields.
void MapToJson(const Frame& frame, std::string& out);

/// The /map message in recordings: MBL's bins as they are, in CDR (ros2msg schema
/// SpatialMapSchema()): half the writer's cost of MapToJson's text, which formats 2,160 numbers.
/// `mbl export` and the console turn it into MapToJson's foxglove.LaserScan for viewers.
inline constexpr std::string_view kSpatialMapSchemaName = "mbl_msgs/msg/SpatialMap";
std::string_view SpatialMapSchema();
void MapToCdr(const Frame& frame, std::string& out);

/// A /frame or /map message that does not read back as a Frame.
class FrameReadError : public std::runtime_error {
 public:
  FrameReadError(std::string field, const std::string& what) : std::runtime_error(what), field_(std::move(field)) {}
  /// The field, as a path into the message ("decision.weights[2][1]", "ranges[7]"); "" for the
  /// message as a whole (not JSON, text after the end).
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// Reads a /frame message and the same tick's /map message ("" when the tick has none; `out.map`
/// is then a default FrameMap; CDR or, in older recordings, JSON) back into `out`, reusing its
/// storage: the inverse of FrameToJson and MapToCdr or MapToJson, so writing `out` again gives
/// the same bytes. JSON null reads back as +infinity
/// for a PSD distance, as nullopt for the optional fields and as NaN elsewhere (the writer's
/// null stands for any non-finite double); probabilities are recomputed from the weights. Other
/// fields (the live display's extras, foxglove.LaserScan's constants) are skipped. A message that
/// is not JSON, lacks a field or has one of the wrong type throws FrameReadError naming it.
void FrameFromJson(std::string_view frame_json, std::string_view map_json, Frame& out);

/// A CDR /map message's bins into `map`; returns its frame number and sets `time` (s). Throws
/// FrameReadError for bytes that are not one (size, encapsulation, a source or unknown flag out of
/// range).
uint64_t MapFromCdr(std::string_view cdr, FrameMap& map, double& time);
/// A CDR /map message as MapToJson's foxglove.LaserScan text, for viewers; FrameReadError as
/// MapFromCdr.
void MapCdrToJson(std::string_view cdr, std::string& out);

/// The letter of a rule status in a frame's decision.status (n, z, a, c, C).
char StatusLetter(RuleStatus status);

/// The JSON schemas of the /frame and /map messages.
std::string FrameJsonSchema();
std::string LaserScanJsonSchema();
/// foxglove.RawImage's JSON schema.
std::string RawImageJsonSchema();
/// A foxglove.RawImage message: `encoding` "rgb8" or "mono8", rows of width * channels bytes.
void RawImageToJson(double time, std::string_view frame_id, int width, int height, std::string_view encoding,
                    std::string_view pixels, std::string& out);

/// Shortest round-trip text of a double ("null" for infinities and NaN, which JSON lacks).
void AppendDouble(std::string& out, double v);
std::string Base64(std::string_view bytes);
/// Appends the base64 text of `bytes` to `out`.
void AppendBase64(std::string& out, std::string_view bytes);
std::string Base64Decode(std::string_view text);

}  // namespace mbl::record
