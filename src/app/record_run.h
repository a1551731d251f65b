#pragma once
// Recording a run (`mbl run --record`, `mbl plan --record`, the console's record) and re-creating
// a run from a recording (`mbl replay`, `mbl path`): the glue between a scene's run and
// src/record. A recording alone reproduces its run: the scene files, robot, rule table, config
// and plan recipe are attachments; seed, time limit and scene options are metadata.
#include <memory>
#include <optional>
#include <string>

#include "app/run_scene.h"
#include "app/scene_args.h"
#include "perception/vision.h"
#include "record/frame.h"
#include "record/mcap.h"
#include "record/recorder.h"
#include "sim/camera.h"
#include "sim/noise.h"
#include "sim/raycast.h"

namespace mbl::app {

/// Attachment names of the run's files (the scene's files keep their own paths as names).
inline constexpr const char* kRulesAttachment = "rules.mbt";
inline constexpr const char* kConfigAttachment = "navigation.yaml";
inline constexpr const char* kQTableAttachment = "qtable.q";
inline constexpr const char* kRulesJsonAttachment = "rules.json";
inline constexpr const char* kMonitorsJsonAttachment = "monitors.json";
inline constexpr const char* kRecipeAttachment = "recipe.yaml";

class RunRecorder {
 public:
  /// Creates the recording and writes the attachments and metadata (InputError when the file
  /// cannot be created or the run is not recordable).
  RunRecorder(const std::string& path, const SceneArgs& scene, const WorldModel& world, const RunOptions& options,
              const record::RecorderOptions& recorder = {});
  /// The frame observer: one frame per control tick, with its camera and edge images.
  void Observe(const record::Frame& frame);
  FrameObserver Observer() {
    return [this](const record::Frame& f) { Observe(f); };
  }
  void Close();

 private:
  std::string path_;
  record::Recorder recorder_;
};

/// With a `path`, a recorder that observes `run` (it must outlive the run's ticks); else nullptr.
std::unique_ptr<RunRecorder> RecordRun(SceneRun& run, const std::string& path, const SceneArgs& scene,
                                       const WorldModel& world, const RunOptions& options,
                                       const record::RecorderOptions& recorder = {});

/// The world of a recording, from its attached scene files and scene options.
WorldModel LoadRecordedWorld(const mcap::McapReader& reader);
/// The goal-module a recording's run metadata names (find_goal before modules were named).
std::string RecordedModule(const mcap::KeyValues& run_metadata);

/// The camera noise of a recording's simulated run, which makes a /camera/render image's noisy
/// pixels again from its frame's draws (FrameCamera::noise); nullopt when the recording keeps the
/// images as sensed or its camera had no noise. InputError for a recording it cannot read.
std::optional<CameraNoiseModel> RecordedCameraNoise(const mcap::McapReader& reader);

/// The camera images of a recording whose frames keep the camera's true views
/// (record::CameraFormat::kView): a frame's render made again from its view and objects in the
/// attached scene, its noise applied from its draws, and the edges a navigation goal-module's
/// vision finds in them, the same pixels as in the recorded run.
class RecordedCamera {
 public:
  /// nullptr when the recording's robot has no camera. InputError for a recording it cannot read.
  static std::unique_ptr<RecordedCamera> Open(const mcap::McapReader& reader);
  RecordedCamera(const RecordedCamera&) = delete;
  RecordedCamera& operator=(const RecordedCamera&) = delete;

  /// Makes the pixels of `frame`'s camera, which must have a view (false when it has none).
  /// InputError naming the frame when its view does not fit the scene (another object count,
  /// another image size) or its draws are out of bounds.
  bool Remake(const record::Frame& frame);
  const Image& Pixels() const { return pixels_; }
  /// The edges in Pixels() (CV_8UC1) where the frame's goal-module finds edges, else nullptr.
  const cv::Mat* Edges() const { return edges_ ? &vision_.Edges() : nullptr; }

 private:
  RecordedCamera(const mcap::McapReader& reader, WorldModel world);
  std::string name_;
  WorldModel world_;
  RayCaster caster_;
  CameraRenderer renderer_;
  std::optional<CameraNoiseModel> noise_;
  Vision vision_;
  std::vector<WorldObject> objects_;
  Image render_, pixels_;
  bool edges_ = false;
};

/// A run re-created from a recording: its world and options (rules and config written to files
/// in `work_dir`, which must exist).
struct RecordedRun {
  WorldModel world;
  RunOptions options;
};
RecordedRun LoadRecordedRun(const mcap::McapReader& reader, const std::string& work_dir);

}  // namespace mbl::app
