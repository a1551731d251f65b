#include "ros2/sim_server.h"

#include <time.h>

#include <chrono>
#include <cmath>
#include <ostream>

#include "ros2/ros2_robot.h"
#include "run/pacer.h"

namespace mbl::ros2 {

namespace {

char* Chars(const char* text) { return const_cast<char*>(text); }  // the C structs' strings are not const

std_msgs_msg_dds__Header_ Header(double time, const char* frame) { return {ToStamp(time), Chars(frame)}; }

double ThreadCpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

double ProcessCpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

}  // namespace

struct SimServer::Streams {
  Participant participant;
  Writer<msg::Clock> clock;
  Writer<msg::Odometry> odom;
  Writer<msg::Odometry> truth;
  std::vector<Writer<msg::Range>> psds;               // as Iron and after have it ...
  std::vector<Writer<msg::HumbleRange>> humble_psds;  // ... or Humble (the profile's distro)
  std::optional<Writer<msg::Image>> camera;
  std::optional<Writer<msg::JointState>> joints;
  Reader<msg::Twist> cmd_vel;
  std::optional<Reader<msg::Float64>> pan;
  std::vector<std::string> psd_frames;

  Streams(const Ros2Profile& p, const RobotSpec& robot, const DdsOptions& dds)
      : participant(dds),
        clock(participant, TopicName("", p.clock), rosgraph_msgs_msg_dds__Clock__desc, Qos::kClock),
        odom(participant, TopicName(p.ns, p.odom), nav_msgs_msg_dds__Odometry__desc, Qos::kSensorData),
        truth(participant, TopicName(p.ns, p.ground_truth.empty() ? "ground_truth/odom" : p.ground_truth),
              nav_msgs_msg_dds__Odometry__desc, Qos::kSensorData),
        cmd_vel(participant, TopicName(p.ns, p.cmd_vel), geometry_msgs_msg_dds__Twist__desc, Qos::kReliable) {
    for (size_t i = 0; i < robot.psds.size(); ++i) {
      const std::string topic = i < p.psd_topics.size() ? p.psd_topics[i] : "psd/" + robot.psds[i].name;
      if (p.range_without_variance) {
        humble_psds.emplace_back(participant, TopicName(p.ns, topic), HumbleRangeType(), Qos::kSensorData);
      } else {
        psds.emplace_back(participant, TopicName(p.ns, topic), sensor_msgs_msg_dds__Range__desc, Qos::kSensorData);
      }
      psd_frames.push_back(robot.psds[i].name);
    }
    if (robot.camera) {
      camera.emplace(participant, TopicName(p.ns, p.camera.empty() ? "camera/image_raw" : p.camera),
                     sensor_msgs_msg_dds__Image__desc, Qos::kSensorData);
      joints.emplace(participant, TopicName(p.ns, p.joint_states.empty() ? "joint_states" : p.joint_states),
                     sensor_msgs_msg_dds__JointState__desc, Qos::kSensorData);
      if (robot.camera->pan_servo)
        pan.emplace(participant, TopicName(p.ns, p.pan_command.empty() ? "camera_pan/command" : p.pan_command),
                    std_msgs_msg_dds__Float64__desc, Qos::kReliable);
    }
  }
};

SimServer::SimServer(const WorldModel& world, const SimRobotOptions& robot, const Ros2Profile& profile,
                     const DdsOptions& dds, std::ostream& log)
    : world_(world),
      profile_(profile),
      log_(log),
      robot_(world, robot),
      s_(std::make_unique<Streams>(profile, world.robot, dds)),
      psd_sent_(world.robot.psds.size(), -1) {}

SimServer::~SimServer() = default;

void SimServer::Publish(const SensorData& data) {
  const double t = data.time;
  s_->clock.Write(msg::Clock{ToStamp(t)});
  const RobotSpec& robot = world_.robot;
  for (size_t i = 0; i < data.psd.size() && i < s_->psd_frames.size(); ++i) {
    if (data.psd[i].time == psd_sent_[i]) continue;  // no new measurement
    psd_sent_[i] = data.psd[i].time;
    msg::Range r{};
    r.header = Header(data.psd[i].time, s_->psd_frames[i].c_str());
    r.radiation_type = 1;     // INFRARED
    r.field_of_view = 0.05f;  // rad: a Sharp PSD's narrow beam
    r.min_range = static_cast<float>(robot.psds[i].min_range);
    r.max_range = static_cast<float>(robot.psds[i].max_range);
    r.range = static_cast<float>(data.psd[i].distance);  // +inf: nothing within range (REP 117)
    r.variance = 0;
    if (i < s_->humble_psds.size()) {
      s_->humble_psds[i].Write({r.header, r.radiation_type, r.field_of_view, r.min_range, r.max_range, r.range});
    } else if (i < s_->psds.size()) {
      s_->psds[i].Write(r);
    }
  }
  if (s_->joints) {
    char* names[] = {Chars(profile_.pan_joint.c_str())};
    double position[] = {data.camera_pan};
    msg::JointState j{};
    j.header = Header(t, "base_link");
    j.name = {1, 1, names, false};
    j.position = {1, 1, position, false};
    s_->joints->Write(j);
  }
  if (data.camera && s_->camera) {
    const CameraFrame& c = *data.camera;
    msg::Image image{};
    image.header = Header(c.time, "camera");
    image.width = static_cast<uint32_t>(c.image.width);
    image.height = static_cast<uint32_t>(c.image.height);
    image.encoding = Chars("rgb8");
    image.step = image.width * 3;
    image.data = {static_cast<uint32_t>(c.image.rgb.size()), static_cast<uint32_t>(c.image.rgb.size()),
                  const_cast<uint8_t*>(c.image.rgb.data()), false};
    s_->camera->Write(image);
  }
  // Odometry last: it is the controller's tick, which then finds this tick's other messages there.
  // The encoders' pose and the commanded speeds; the true pose (for scoring) goes just before.
  static constexpr double kNoCovariance[36] = {};
  msg::Odometry odom{};
  odom.header = Header(t, "odom");
  odom.child_frame_id = Chars("base_link");
  odom.pose.pose.position = {data.odometry.x, data.odometry.y, 0};
  odom.pose.pose.orientation = YawQuaternion(data.odometry.theta);
  std::copy(std::begin(kNoCovariance), std::end(kNoCovariance), odom.pose.covariance);
  odom.twist.twist.linear.x = command_.v;
  odom.twist.twist.angular.z = command_.omega;
  if (const auto truth = robot_.Truth()) {
    msg::Odometry g = odom;
    g.header.frame_id = Chars("world");
    g.pose.pose.position = {truth->pose.x, truth->pose.y, 0};
    g.pose.pose.orientation = YawQuaternion(truth->pose.theta);
    s_->truth.Write(g);
  }
  s_->odom.Write(odom);
}

void SimServer::TakeCommands(double now) {
  s_->cmd_vel.Take([&](const msg::Twist& m, const dds_sample_info_t&) {
    if (!std::isfinite(m.linear.x) || !std::isfinite(m.angular.z)) {
      ++stats_.rejected;
      return;
    }
    command_.v = m.linear.x;
    command_.omega = m.angular.z;
    last_command_time_ = now;
    ++stats_.commands;
    const bool moving = m.linear.x != 0 || m.angular.z != 0;
    if (stopped_for_timeout_ && stats_.commands > 1 && moving) log_ << "serve: cmd_vel again at t = " << now << " s\n";
    stopped_for_timeout_ = false;
  });
  if (s_->pan) {
    s_->pan->Take([&](const msg::Float64& m, const dds_sample_info_t&) {
      if (std::isfinite(m.data)) command_.camera_pan = m.data;
    });
  }
  const int writers = s_->cmd_vel.Matched();
  if (writers > 1 && !conflict_) {
    log_ << "serve: " << writers << " nodes publish " << s_->cmd_vel.Topic()
         << ": the robot stands still until only one does\n";
  }
  conflict_ = writers > 1;
  if (!stopped_for_timeout_ && now - last_command_time_ > profile_.cmd_timeout) {
    log_ << "serve: no cmd_vel for " << profile_.cmd_timeout << " s at t = " << now << " s: the robot stops\n";
    stopped_for_timeout_ = true;
    ++stats_.command_timeouts;
  }
  if (stopped_for_timeout_ || conflict_) command_.v = command_.omega = 0;
}

ServeStats SimServer::Run(const ServeOptions& options) {
  Pacer pacer(options.speed);
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = ProcessCpu();
  SensorData data = robot_.Sense();
  const double period = robot_.Options().control_period;
  pacer.WaitUntil(data.time);  // t = 0 is now
  for (;;) {
    const double c0 = ThreadCpu();
    Publish(data);
    stats_.publish_cpu += ThreadCpu() - c0;
    ++stats_.ticks;
    if (StopRequested() || data.time >= options.duration) break;
    // The controller answers this tick's data while the wall clock catches up with the next.
    const double lag = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count() -
                       data.time / options.speed;
    if (lag > period / options.speed) ++stats_.late_ticks;
    pacer.WaitUntil(data.time + period);
    TakeCommands(data.time);
    robot_.Act(command_);
    robot_.Recycle(std::move(data));
    data = robot_.Sense();
  }
  stats_.sim_time = data.time;
  stats_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  stats_.cpu_time = ProcessCpu() - cpu_start;
  return stats_;
}

}  // namespace mbl::ros2
