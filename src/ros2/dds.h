#pragma once
// A thin C++ layer over Cyclone DDS's C API with ROS 2's conventions: topic names "rt/" +
// namespace + name, the QoS profiles ROS 2 gives each kind of stream, and time stamps as
// builtin_interfaces/Time. Handles are owned (deleted with their object); samples are read on
// loan and handed to a callback, so no message is copied twice.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "ros2_messages.h"

namespace mbl::ros2 {

/// Where and how a process joins DDS.
struct DdsOptions {
  uint32_t domain = 0;  ///< ROS_DOMAIN_ID
  /// Network interface to use: "" = loopback only (nothing beyond this machine hears MBL), unless
  /// CYCLONEDDS_URI is set, whose configuration then applies unchanged.
  std::string interface;
  uint32_t max_sample_bytes = 16u << 20;  ///< larger samples are dropped by DDS, in and out
};

/// The Cyclone configuration (XML) the options stand for; "" when CYCLONEDDS_URI is to be used.
std::string DdsConfig(const DdsOptions& options);

/// ROS 2's QoS profiles (rmw_qos_profile_*): sensor data best-effort, keep last 5; commands and
/// the default reliable, keep last 10; the clock best-effort, keep last 1. All volatile.
enum class Qos { kSensorData, kReliable, kClock };

/// "rt/" + namespace + "/" + name, with the slashes ROS 2 puts there ("" namespace: "rt/name";
/// a name beginning with '/' is absolute and ignores the namespace).
std::string TopicName(std::string_view ns, std::string_view name);

/// An owned DDS entity handle.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();
  dds_entity_t get() const { return handle_; }

 private:
  dds_entity_t handle_ = 0;
};

/// Throws std::runtime_error naming `what` when `rc` is a DDS error; returns it otherwise.
dds_return_t Check(dds_return_t rc, std::string_view what);

class Participant {
 public:
  explicit Participant(const DdsOptions& options);
  dds_entity_t get() const { return participant_.get(); }
  uint32_t Domain() const { return domain_; }

 private:
  uint32_t domain_;
  Entity participant_;
};

/// A topic's writer of message type T (the idlc-generated struct of its descriptor).
template <class T>
class Writer {
 public:
  Writer(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos);
  /// Publishes one message (DDS copies it into its CDR form before returning).
  void Write(const T& message) { Check(dds_write(writer_.get(), &message), "dds_write " + topic_); }
  /// Waits up to `seconds` until reliable readers have acknowledged what was written (true: they have).
  bool WaitForAcks(double seconds);
  /// Readers matched now.
  int Matched() const;
  const std::string& Topic() const { return topic_; }
  dds_entity_t get() const { return writer_.get(); }

 private:
  std::string topic_;
  Entity topic_entity_;
  Entity writer_;
};

/// A topic's reader: Take hands every waiting message to `f(message, info)` and returns how many.
template <class T>
class Reader {
 public:
  Reader(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos);
  int Take(const std::function<void(const T&, const dds_sample_info_t&)>& f);
  /// Writers matched now.
  int Matched() const;
  const std::string& Topic() const { return topic_; }
  dds_entity_t get() const { return reader_.get(); }

 private:
  std::string topic_;
  Entity topic_entity_;
  Entity reader_;
};

namespace detail {
/// Creates the topic and a writer (reader) on it with `qos`; throws naming the topic.
void MakeWriter(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos,
                Entity& topic_entity, Entity& writer);
void MakeReader(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos,
                Entity& topic_entity, Entity& reader);
/// Takes up to 16 loaned samples at a time, calls `f(sample, info)` for each valid one.
int Take(dds_entity_t reader, const std::function<void(const void*, const dds_sample_info_t&)>& f);
bool WaitForAcks(dds_entity_t writer, double seconds);
int MatchedReaders(dds_entity_t writer);
int MatchedWriters(dds_entity_t reader);
}  // namespace detail

template <class T>
Writer<T>::Writer(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos)
    : topic_(topic) {
  detail::MakeWriter(participant, topic, type, qos, topic_entity_, writer_);
}
template <class T>
bool Writer<T>::WaitForAcks(double seconds) {
  return detail::WaitForAcks(writer_.get(), seconds);
}
template <class T>
int Writer<T>::Matched() const {
  return detail::MatchedReaders(writer_.get());
}
template <class T>
Reader<T>::Reader(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos)
    : topic_(topic) {
  detail::MakeReader(participant, topic, type, qos, topic_entity_, reader_);
}
template <class T>
int Reader<T>::Take(const std::function<void(const T&, const dds_sample_info_t&)>& f) {
  return detail::Take(reader_.get(), [&f](const void* sample, const dds_sample_info_t& info) {
    f(*static_cast<const T*>(sample), info);
  });
}
template <class T>
int Reader<T>::Matched() const {
  return detail::MatchedWriters(reader_.get());
}

/// builtin_interfaces/Time of `seconds` (>= 0) and back.
builtin_interfaces_msg_dds__Time_ ToStamp(double seconds);
double FromStamp(const builtin_interfaces_msg_dds__Time_& stamp);

/// Yaw (rad) of a quaternion, and the quaternion of a yaw about z.
double YawOf(const geometry_msgs_msg_dds__Quaternion_& q);
geometry_msgs_msg_dds__Quaternion_ YawQuaternion(double yaw);

// The message types MBL uses (short names for the generated structs).
namespace msg {
using Twist = geometry_msgs_msg_dds__Twist_;
using Odometry = nav_msgs_msg_dds__Odometry_;
using Image = sensor_msgs_msg_dds__Image_;
using Range = sensor_msgs_msg_dds__Range_;
using LaserScan = sensor_msgs_msg_dds__LaserScan_;
using JointState = sensor_msgs_msg_dds__JointState_;
using Float64 = std_msgs_msg_dds__Float64_;
using Clock = rosgraph_msgs_msg_dds__Clock_;
using HumbleRange = humble_sensor_msgs_msg_dds__Range_;  ///< sensor_msgs/Range before Iron
}  // namespace msg

/// The descriptor of Humble's sensor_msgs/Range under the type name ROS 2 gives it on the wire.
const dds_topic_descriptor_t& HumbleRangeType();

}  // namespace mbl::ros2
