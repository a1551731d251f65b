#include "ros2/ros2_robot.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <limits>
#include <ostream>

#include "core/error.h"
#include "core/rule.h"

namespace mbl::ros2 {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnStopSignal(int signal) {
  g_stop.store(true);
  std::signal(signal, SIG_DFL);  // a second one ends the process at once
}

using SteadyClock = std::chrono::steady_clock;

double Seconds(SteadyClock::duration d) { return std::chrono::duration<double>(d).count(); }

/// The message's stamp, or nullopt when it is not a time (nanosec past a second).
std::optional<double> StampOf(const std_msgs_msg_dds__Header_& header) {
  if (header.stamp.nanosec >= 1000000000u) return std::nullopt;
  return FromStamp(header.stamp);
}

}  // namespace

void RequestStop() { g_stop.store(true); }
bool StopRequested() { return g_stop.load(); }

void StopOnSignals() {
  g_stop.store(false);
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

struct Ros2Robot::Streams {
  Participant participant;
  Writer<msg::Twist> cmd_vel;
  Reader<msg::Twist> cmd_vel_peers;  // counts the writers of cmd_vel: ours and any other's
  Reader<msg::Odometry> odom;
  std::vector<Reader<msg::Range>> psds;               // Range with variance (Iron and after) ...
  std::vector<Reader<msg::HumbleRange>> humble_psds;  // ... or without (Humble and before)
  std::vector<std::string> psd_topics;                // either's, in the robot's PSD order
  std::optional<Reader<msg::LaserScan>> scan;
  std::optional<Reader<msg::Image>> camera;
  std::optional<Reader<msg::JointState>> joints;
  std::optional<Writer<msg::Float64>> pan;
  std::optional<Reader<msg::Odometry>> truth;
  Entity waitset;
  Entity odom_ready;

  Streams(const Ros2Profile& p, const DdsOptions& dds)
      : participant(dds),
        cmd_vel(participant, TopicName(p.ns, p.cmd_vel), geometry_msgs_msg_dds__Twist__desc, Qos::kReliable),
        cmd_vel_peers(participant, TopicName(p.ns, p.cmd_vel), geometry_msgs_msg_dds__Twist__desc, Qos::kReliable),
        odom(participant, TopicName(p.ns, p.odom), nav_msgs_msg_dds__Odometry__desc, Qos::kSensorData) {
    for (const std::string& topic : p.psd_topics) {
      psd_topics.push_back(TopicName(p.ns, topic));
      if (p.range_without_variance) {
        humble_psds.emplace_back(participant, psd_topics.back(), HumbleRangeType(), Qos::kSensorData);
      } else {
        psds.emplace_back(participant, psd_topics.back(), sensor_msgs_msg_dds__Range__desc, Qos::kSensorData);
      }
    }
    if (!p.scan.empty())
      scan.emplace(participant, TopicName(p.ns, p.scan), sensor_msgs_msg_dds__LaserScan__desc, Qos::kSensorData);
    if (!p.camera.empty())
      camera.emplace(participant, TopicName(p.ns, p.camera), sensor_msgs_msg_dds__Image__desc, Qos::kSensorData);
    if (!p.joint_states.empty())
      joints.emplace(participant, TopicName(p.ns, p.joint_states), sensor_msgs_msg_dds__JointState__desc,
                     Qos::kSensorData);
    if (p.robot.camera && p.robot.camera->pan_servo && !p.pan_command.empty())
      pan.emplace(participant, TopicName(p.ns, p.pan_command), std_msgs_msg_dds__Float64__desc, Qos::kReliable);
    if (!p.ground_truth.empty())
      truth.emplace(participant, TopicName(p.ns, p.ground_truth), nav_msgs_msg_dds__Odometry__desc, Qos::kSensorData);
    waitset = Entity(Check(dds_create_waitset(participant.get()), "dds_create_waitset"));
    odom_ready = Entity(Check(dds_create_readcondition(odom.get(), DDS_ANY_STATE), "dds_create_readcondition"));
    Check(dds_waitset_attach(waitset.get(), odom_ready.get(), 0), "dds_waitset_attach");
  }
};

Ros2Robot::Ros2Robot(const Ros2Profile& profile, const DdsOptions& dds, std::ostream& log)
    : profile_(profile), log_(log), s_(std::make_unique<Streams>(profile, dds)) {
  data_.psd.assign(profile.robot.psds.size(), PsdReading{0, std::numeric_limits<double>::infinity()});
  psd_stamp_.assign(profile.robot.psds.size(), -1);
  if (profile.robot.camera) data_.camera_pan = profile.robot.camera->pan;
}

Ros2Robot::~Ros2Robot() {
  try {
    Stop();
  } catch (const std::exception&) {  // (DDS gone already: nothing left to tell the robot)
  }
}

void Ros2Robot::Reject(const std::string& topic, const std::string& why) {
  ++rejected_;
  // Each kind once, and a bounded number of kinds: a robot sending ever other sizes fills neither
  // the memory nor the log.
  constexpr size_t kKinds = 32;
  const std::string kind = topic + ": " + why;
  if (warned_.size() > kKinds || std::find(warned_.begin(), warned_.end(), kind) != warned_.end()) return;
  if (warned_.size() == kKinds) {
    warned_.push_back("");
    log_ << "ros2: more kinds of bad messages than " << kKinds << ": no more are reported (all are counted)\n";
    return;
  }
  warned_.push_back(kind);
  log_ << "ros2: dropped a message on " << kind << " (reported once)\n" << std::flush;
}

void Ros2Robot::SetFault(const std::string& reason, const std::string& message) {
  if (fault_) return;
  fault_ = RobotFault{reason, message};
  log_ << "ros2: " << message << ": the robot is stopped\n" << std::flush;
  Stop();
}

void Ros2Robot::Drain() {
  const Ros2Profile& p = profile_;
  const auto robot_time = [this](double stamp) {
    if (!t0_) t0_ = stamp;
    return stamp - *t0_;
  };
  s_->odom.Take([&](const msg::Odometry& m, const dds_sample_info_t&) {
    const auto stamp = StampOf(m.header);
    const auto& pose = m.pose.pose;
    const double yaw = YawOf(pose.orientation);
    if (!stamp || !std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) || !std::isfinite(yaw))
      return Reject(s_->odom.Topic(), "a stamp or pose that is not a number");
    const double t = robot_time(*stamp);
    if (have_odom_ && t < odom_stamp_) return Reject(s_->odom.Topic(), "a stamp earlier than the one before");
    odom_stamp_ = t;
    data_.time = t;
    // A calibrated odometry scale stretches the way travelled from the first pose.
    if (!odom_origin_) odom_origin_ = Vec2{pose.position.x, pose.position.y};
    const double k = profile_.calibration ? profile_.calibration->odometry_scale : 1.0;
    data_.odometry = {odom_origin_->x + k * (pose.position.x - odom_origin_->x),
                      odom_origin_->y + k * (pose.position.y - odom_origin_->y), yaw};
    have_odom_ = new_odom_ = true;
  });
  const auto psd_value = [](double r, const PsdSpec& spec) {
    // REP 117: +inf nothing within range, -inf too close to measure.
    if (r == -std::numeric_limits<double>::infinity()) return spec.min_range;
    if (r > spec.max_range) return std::numeric_limits<double>::infinity();
    return std::max(r, spec.min_range);
  };
  const auto take_ranges = [&](auto& readers) {
    for (size_t i = 0; i < readers.size(); ++i) {
      readers[i].Take([&](const auto& m, const dds_sample_info_t&) {
        const auto stamp = StampOf(m.header);
        if (!stamp) return Reject(readers[i].Topic(), "a stamp that is not a time");
        if (std::isnan(m.range)) return Reject(readers[i].Topic(), "a range that is not a number (NaN)");
        const double t = robot_time(*stamp);
        data_.psd[i] = {t, psd_value(m.range, p.robot.psds[i])};
        psd_stamp_[i] = t;
      });
    }
  };
  take_ranges(s_->psds);
  take_ranges(s_->humble_psds);
  if (s_->scan) {
    s_->scan->Take([&](const msg::LaserScan& m, const dds_sample_info_t&) {
      const auto stamp = StampOf(m.header);
      const double inc = m.angle_increment;
      if (!stamp || !std::isfinite(m.angle_min) || !std::isfinite(inc) || inc == 0 || m.ranges._length > 100000)
        return Reject(s_->scan->Topic(), "a stamp, angles or a ray count that make no scan");
      const double t = robot_time(*stamp);
      for (size_t k = 0; k < p.robot.psds.size(); ++k) {
        const PsdSpec& spec = p.robot.psds[k];
        double best = std::numeric_limits<double>::infinity();
        for (uint32_t j = 0; j < m.ranges._length; ++j) {
          const double a = m.angle_min + inc * j;
          if (std::abs(std::remainder(a - spec.angle, 2 * kPi)) > p.scan_sector / 2) continue;
          const double r = m.ranges._buffer[j];
          if (std::isfinite(r) && r >= m.range_min && r <= m.range_max) best = std::min(best, r);
        }
        data_.psd[k] = {t, psd_value(best, spec)};
        psd_stamp_[k] = t;
      }
    });
  }
  if (s_->joints) {
    s_->joints->Take([&](const msg::JointState& m, const dds_sample_info_t&) {
      const auto stamp = StampOf(m.header);
      if (!stamp) return Reject(s_->joints->Topic(), "a stamp that is not a time");
      for (uint32_t j = 0; j < m.name._length; ++j) {
        if (!m.name._buffer[j] || p.pan_joint != m.name._buffer[j]) continue;
        if (j >= m.position._length || !std::isfinite(m.position._buffer[j]))
          return Reject(s_->joints->Topic(), "no position (or NaN) for joint " + p.pan_joint);
        data_.camera_pan = m.position._buffer[j];
        joint_stamp_ = robot_time(*stamp);
      }
    });
  }
  if (s_->camera) {
    const CameraSpec& spec = *p.robot.camera;
    s_->camera->Take([&](const msg::Image& m, const dds_sample_info_t& info) {
      const std::string& topic = s_->camera->Topic();
      const auto stamp = StampOf(m.header);
      if (!stamp) return Reject(topic, "a stamp that is not a time");
      const std::string encoding = m.encoding ? m.encoding : "";
      const int channels = encoding == "rgb8" || encoding == "bgr8" ? 3 : encoding == "mono8" ? 1 : 0;
      if (channels == 0) return Reject(topic, "encoding '" + encoding + "' (expected rgb8, bgr8 or mono8)");
      if (static_cast<int>(m.width) != spec.width || static_cast<int>(m.height) != spec.height) {
        return Reject(topic, std::to_string(m.width) + "x" + std::to_string(m.height) + " image (the robot file says " +
                                 std::to_string(spec.width) + "x" + std::to_string(spec.height) + ")");
      }
      const size_t row = static_cast<size_t>(m.width) * channels;
      if (m.step < row || m.data._length < static_cast<size_t>(m.step) * m.height)
        return Reject(topic, "step or data too short for the width and height");
      CameraFrame frame;
      if (frame_) {
        frame.image = std::move(frame_->image);  // an unread frame gives its buffer to the newer one
      } else if (!spare_images_.empty()) {
        frame.image = std::move(spare_images_.back());
        spare_images_.pop_back();
      }
      frame.time = robot_time(*stamp);
      frame.index = frame_index_++;
      frame.pan = data_.camera_pan;
      frame.tilt = spec.tilt;
      frame.image.width = spec.width;
      frame.image.height = spec.height;
      frame.image.rgb.resize(row / channels * 3 * m.height);
      uint8_t* out = frame.image.rgb.data();
      for (uint32_t y = 0; y < m.height; ++y) {
        const uint8_t* in = m.data._buffer + static_cast<size_t>(m.step) * y;
        if (encoding == "rgb8") {
          std::memcpy(out, in, row);
          out += row;
        } else {
          for (uint32_t x = 0; x < m.width; ++x, out += 3) {
            const uint8_t* px = in + x * channels;
            out[0] = encoding == "bgr8" ? px[2] : px[0];
            out[1] = encoding == "bgr8" ? px[1] : px[0];
            out[2] = px[0];
          }
        }
      }
      frame_ = std::move(frame);
      camera_stamp_ = frame_->time;
      pending_source_ns_ = info.source_timestamp;
    });
  }
  if (s_->truth) {
    s_->truth->Take([&](const msg::Odometry& m, const dds_sample_info_t&) {
      const auto& pose = m.pose.pose;
      const double yaw = YawOf(pose.orientation);
      if (std::isfinite(pose.position.x) && std::isfinite(pose.position.y) && std::isfinite(yaw))
        truth_ = Pose2{pose.position.x, pose.position.y, yaw};
    });
  }
}

const std::string& Ros2Robot::PsdTopic(size_t i) const { return s_->scan ? s_->scan->Topic() : s_->psd_topics[i]; }

void Ros2Robot::CheckStreams() {
  if (fault_ || !have_odom_) return;
  if (const int writers = s_->cmd_vel_peers.Matched(); writers > 1) {
    return SetFault("cmd_vel_conflict", "another node publishes " + s_->cmd_vel.Topic() + " too (" +
                                            std::to_string(writers) + " publishers)");
  }
  if (const int writers = s_->odom.Matched(); writers > 1) {
    return SetFault("sensor_conflict",
                    std::to_string(writers) + " nodes publish " + s_->odom.Topic() + ": which one is the robot?");
  }
  const auto stale = [&](const std::string& topic, double stamp, double timeout) {
    if (stamp < 0 || odom_stamp_ - stamp <= timeout) return false;
    SetFault("sensor_timeout", topic + " silent for " + FormatNumber(std::round((odom_stamp_ - stamp) * 100) / 100) +
                                   " s of robot time (the profile allows " + FormatNumber(timeout) + " s)");
    return true;
  };
  for (size_t i = 0; i < psd_stamp_.size(); ++i) {
    if (stale(PsdTopic(i), psd_stamp_[i], profile_.psd_timeout)) return;
  }
  if (s_->camera && stale(s_->camera->Topic(), camera_stamp_, profile_.camera_timeout)) return;
  if (s_->joints) stale(s_->joints->Topic(), joint_stamp_, profile_.joint_timeout);
}

void Ros2Robot::WaitForTopics() {
  const auto start = SteadyClock::now();
  bool said = false;
  for (;;) {
    Drain();
    std::vector<std::string> silent;
    if (!have_odom_) silent.push_back(s_->odom.Topic());
    for (size_t i = 0; i < psd_stamp_.size(); ++i) {
      const std::string& topic = PsdTopic(i);
      if (psd_stamp_[i] < 0 && std::find(silent.begin(), silent.end(), topic) == silent.end()) silent.push_back(topic);
    }
    if (s_->camera && camera_stamp_ < 0) silent.push_back(s_->camera->Topic());
    if (s_->joints && joint_stamp_ < 0) silent.push_back(s_->joints->Topic());
    std::string list;
    for (const std::string& t : silent) list += (list.empty() ? "" : ", ") + t;
    if (silent.empty()) {
      if (said) log_ << "ros2: every topic is publishing\n" << std::flush;
      return;
    }
    if (g_stop.load()) throw InputError({"ros2", 0, 0}, "interrupted while waiting for " + list);
    const double waited = Seconds(SteadyClock::now() - start);
    if (waited > profile_.start_timeout) {
      // A range topic with a publisher but no message read: the robot's Range is another
      // distribution's (DDS matched the type name, the bytes did not fit).
      std::string unreadable;
      for (size_t i = 0; i < s_->psds.size(); ++i) {
        if (psd_stamp_[i] < 0 && s_->psds[i].Matched() > 0)
          unreadable += (unreadable.empty() ? "" : ", ") + s_->psd_topics[i];
      }
      for (size_t i = 0; i < s_->humble_psds.size(); ++i) {
        if (psd_stamp_[i] < 0 && s_->humble_psds[i].Matched() > 0)
          unreadable += (unreadable.empty() ? "" : ", ") + s_->psd_topics[i];
      }
      const std::string hint =
          unreadable.empty() ? ""
                             : "; " + unreadable + " " + (unreadable.find(',') == std::string::npos ? "has" : "have") +
                                   " a publisher whose messages do not read as this profile's sensor_msgs/Range: is "
                                   "the robot's ROS 2 another distribution? (`distro: humble` in the profile, or not)";
      throw InputError({"ros2", 0, 0}, "no valid message on " + list + " within " +
                                           FormatNumber(profile_.start_timeout) + " s (DDS domain " +
                                           std::to_string(s_->participant.Domain()) +
                                           "): is the robot publishing them? (`ros2 topic list` on its side)" + hint);
    }
    if (!said && waited > 0.5) {
      log_ << "ros2: waiting for " << list << " (domain " << s_->participant.Domain() << ")\n" << std::flush;
      said = true;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
}

SensorData Ros2Robot::Sense() {
  const auto start = SteadyClock::now();
  new_odom_ = false;
  while (!fault_) {
    Drain();
    CheckStreams();
    if (fault_ || new_odom_) break;
    if (g_stop.load()) {
      SetFault("aborted", "interrupted");
      break;
    }
    const double waited = Seconds(SteadyClock::now() - start);
    if (waited > profile_.odom_timeout) {
      SetFault("sensor_timeout",
               s_->odom.Topic() + " silent for " + FormatNumber(profile_.odom_timeout) + " s (the control tick)");
      break;
    }
    const double slice = std::min(0.05, profile_.odom_timeout - waited);
    dds_waitset_wait(s_->waitset.get(), nullptr, 0, static_cast<dds_duration_t>(std::max(slice, 0.0) * 1e9) + 1);
  }
  SensorData out;
  out.time = data_.time;
  out.psd = data_.psd;
  out.camera_pan = data_.camera_pan;
  out.odometry = data_.odometry;
  if (frame_) {
    out.camera = std::move(frame_);
    frame_.reset();
  }
  return out;
}

void Ros2Robot::Recycle(SensorData&& data) {
  if (data.camera && spare_images_.size() < 2) spare_images_.push_back(std::move(data.camera->image));
}

void Ros2Robot::Act(const Command& command) {
  if (fault_) return;
  const RobotSpec& r = profile_.robot;
  if (!std::isfinite(command.v) || !std::isfinite(command.omega)) {
    return SetFault("other", "the controller commanded a speed that is not a number");
  }
  msg::Twist twist{};
  twist.linear.x = std::clamp(command.v, -r.max_speed, r.max_speed);
  twist.angular.z = std::clamp(command.omega, -r.max_turn, r.max_turn);
  s_->cmd_vel.Write(twist);
  if (pending_source_ns_ > 0) {
    latency_ms_.push_back(static_cast<double>(dds_time() - pending_source_ns_) * 1e-6);
    pending_source_ns_ = 0;
  }
  if (s_->pan && command.camera_pan && std::isfinite(*command.camera_pan)) {
    const double pan = std::clamp(*command.camera_pan, r.camera->pan_min, r.camera->pan_max);
    // Sent on change, and again now and then: a reliable topic, but a robot may restart.
    if (!pan_sent_ || std::abs(pan - *pan_sent_) > 1e-4 || data_.time - pan_sent_time_ > 0.5) {
      s_->pan->Write(msg::Float64{pan});
      pan_sent_ = pan;
      pan_sent_time_ = data_.time;
    }
  }
}

void Ros2Robot::Stop() {
  if (!s_) return;
  const msg::Twist zero{};
  s_->cmd_vel.Write(zero);
  s_->cmd_vel.WaitForAcks(0.2);
}

std::optional<GroundTruth> Ros2Robot::Truth() const {
  if (!truth_) return std::nullopt;
  GroundTruth truth;
  truth.pose = *truth_;
  return truth;
}

LatencyStats Ros2Robot::Latency() const {
  LatencyStats stats;
  stats.frames = latency_ms_.size();
  if (latency_ms_.empty()) return stats;
  std::vector<double> v = latency_ms_;
  std::sort(v.begin(), v.end());
  stats.median_ms = v[v.size() / 2];
  stats.p95_ms = v[std::min(v.size() - 1, v.size() * 95 / 100)];
  return stats;
}

}  // namespace mbl::ros2
