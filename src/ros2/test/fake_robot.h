#pragma once
// A synthetic ROS 2 robot written directly against Cyclone DDS's C API and the structs idlc
// generates from the ROS 2 IDL: nothing of MBL's DDS layer, so the tests check MBL against the
// wire conventions rather than against itself. It publishes the S4Y profile's topics as a ROS 2
// driver would and records the commands it receives.
#include <dds/dds.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "ros2_messages.h"

namespace mbl::ros2::test {

/// The loopback configuration a ROS 2 machine uses for ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST.
inline void JoinLoopback(uint32_t domain) {
  const char* config =
      "<CycloneDDS><Domain><General><Interfaces><NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/>"
      "</Interfaces></General></Domain></CycloneDDS>";
  const dds_entity_t d = dds_create_domain(domain, config);
  if (d < 0 && d != DDS_RETCODE_PRECONDITION_NOT_MET) throw std::runtime_error("dds_create_domain failed");
}

/// What a matched endpoint announced: its type name and reliability.
struct Endpoint {
  std::string topic, type;
  bool reliable = false;
};

/// Humble's sensor_msgs/Range (no variance) under the type name ROS 2 puts on the wire.
inline const dds_topic_descriptor_t& HumbleRange() {
  const dds_topic_descriptor_t& d = humble_sensor_msgs_msg_dds__Range__desc;
  static const dds_topic_descriptor_t named{
      d.m_size, d.m_align, d.m_flagset,        d.m_nkeys,      "sensor_msgs::msg::dds_::Range_", d.m_keys, d.m_nops,
      d.m_ops,  d.m_meta,  d.type_information, d.type_mapping, d.restrict_data_representation};
  return named;
}

class FakeRobot {
 public:
  /// `humble`: its ranges are Humble's sensor_msgs/Range.
  explicit FakeRobot(uint32_t domain, bool humble = false) : humble_(humble) {
    JoinLoopback(domain);
    pp_ = dds_create_participant(domain, nullptr, nullptr);
    if (pp_ < 0) throw std::runtime_error("dds_create_participant failed");
    dds_qos_t* sensor = dds_create_qos();
    dds_qset_reliability(sensor, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(sensor, DDS_HISTORY_KEEP_LAST, 5);
    dds_qos_t* reliable = dds_create_qos();
    dds_qset_reliability(reliable, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(reliable, DDS_HISTORY_KEEP_LAST, 100);
    odom_ = Writer("rt/odom", &nav_msgs_msg_dds__Odometry__desc, sensor);
    for (const char* t : {"rt/psd/front", "rt/psd/left", "rt/psd/right"})
      psd_.push_back(Writer(t, humble ? &HumbleRange() : &sensor_msgs_msg_dds__Range__desc, sensor));
    image_ = Writer("rt/camera/image_raw", &sensor_msgs_msg_dds__Image__desc, sensor);
    joints_ = Writer("rt/joint_states", &sensor_msgs_msg_dds__JointState__desc, sensor);
    cmd_vel_ = Reader("rt/cmd_vel", &geometry_msgs_msg_dds__Twist__desc, reliable);
    pan_ = Reader("rt/camera_pan/command", &std_msgs_msg_dds__Float64__desc, reliable);
    dds_delete_qos(sensor);
    dds_delete_qos(reliable);
  }
  ~FakeRobot() { dds_delete(pp_); }
  FakeRobot(const FakeRobot&) = delete;
  FakeRobot& operator=(const FakeRobot&) = delete;

  // What the next Publish sends (each may be changed by a test).
  double x = 0, y = 0, yaw = 0;
  float ranges[3] = {0.5f, 1.0f, 1.5f};
  double pan = 0;
  std::string encoding = "rgb8";
  uint32_t width = 160, height = 120;
  bool send_odom = true, send_psd_left = true, send_image = true;

  /// One tick at robot time `t` (s since the epoch of its clock): ranges, joints, an image when
  /// `image`, then the odometry (the tick).
  void Publish(double t, bool image) {
    const long long ns = std::llround(t * 1e9);
    const builtin_interfaces_msg_dds__Time_ stamp{static_cast<int32_t>(ns / 1000000000),
                                                  static_cast<uint32_t>(ns % 1000000000)};
    char frame[] = "base_link";
    for (int i = 0; i < 3; ++i) {
      if (i == 1 && !send_psd_left) continue;
      sensor_msgs_msg_dds__Range_ r{};
      r.header = {stamp, frame};
      r.radiation_type = 1;
      r.min_range = 0.05f;
      r.max_range = 2.0f;
      r.range = ranges[i];
      if (humble_) {
        const humble_sensor_msgs_msg_dds__Range_ h{r.header,    r.radiation_type, r.field_of_view,
                                                   r.min_range, r.max_range,      r.range};
        dds_write(psd_[i], &h);
      } else {
        dds_write(psd_[i], &r);
      }
    }
    char joint[] = "camera_pan";
    char* names[] = {joint};
    double positions[] = {pan};
    sensor_msgs_msg_dds__JointState_ j{};
    j.header = {stamp, frame};
    j.name = {1, 1, names, false};
    j.position = {1, 1, positions, false};
    dds_write(joints_, &j);
    if (image && send_image) {
      const uint32_t channels = encoding == "mono8" ? 1 : 3;
      // A grey-green floor, nothing red: the first channel darker than the others, so that
      // a swap of red and blue shows.
      pixels.assign(static_cast<size_t>(width) * height * channels, 90);
      for (size_t k = 0; k < pixels.size(); k += channels) pixels[k] = 60;
      sensor_msgs_msg_dds__Image_ m{};
      m.header = {stamp, frame};
      m.width = width;
      m.height = height;
      m.encoding = encoding.data();
      m.step = width * channels;
      m.data = {static_cast<uint32_t>(pixels.size()), static_cast<uint32_t>(pixels.size()), pixels.data(), false};
      dds_write(image_, &m);
    }
    if (!send_odom) return;
    nav_msgs_msg_dds__Odometry_ o{};
    char odom_frame[] = "odom";
    o.header = {stamp, odom_frame};
    o.child_frame_id = frame;
    o.pose.pose.position = {x, y, 0};
    o.pose.pose.orientation = {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
    dds_write(odom_, &o);
  }

  /// Takes every command that arrived; returns the twists (linear.x, angular.z) in order.
  std::vector<std::pair<double, double>> Twists() {
    Take<geometry_msgs_msg_dds__Twist_>(
        cmd_vel_, [this](const geometry_msgs_msg_dds__Twist_& t) { twists.emplace_back(t.linear.x, t.angular.z); });
    Take<std_msgs_msg_dds__Float64_>(pan_, [this](const std_msgs_msg_dds__Float64_& f) { pans.push_back(f.data); });
    return twists;
  }
  std::vector<std::pair<double, double>> twists;
  std::vector<double> pans;

  /// The writers matched with our readers of cmd_vel and the pan command, as they announced themselves.
  std::vector<Endpoint> CommandWriters() const {
    std::vector<Endpoint> out;
    for (dds_entity_t reader : {cmd_vel_, pan_}) {
      dds_instance_handle_t handles[8];
      const dds_return_t n = dds_get_matched_publications(reader, handles, 8);
      for (dds_return_t i = 0; i < n && i < 8; ++i) {
        dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, handles[i]);
        if (!e) continue;
        Endpoint ep{e->topic_name, e->type_name, false};
        dds_reliability_kind_t kind{};
        dds_duration_t blocking = 0;
        if (dds_qget_reliability(e->qos, &kind, &blocking)) ep.reliable = kind == DDS_RELIABILITY_RELIABLE;
        out.push_back(ep);
        dds_builtintopic_free_endpoint(e);
      }
    }
    return out;
  }

  /// Readers matched with our odometry writer (1 once MBL listens).
  int OdomReaders() const {
    dds_publication_matched_status_t s{};
    dds_get_publication_matched_status(odom_, &s);
    return static_cast<int>(s.current_count);
  }

  dds_entity_t Participant() const { return pp_; }
  std::vector<uint8_t> pixels;

 private:
  dds_entity_t Writer(const char* name, const dds_topic_descriptor_t* desc, const dds_qos_t* qos) {
    const dds_entity_t topic = dds_create_topic(pp_, desc, name, nullptr, nullptr);
    const dds_entity_t w = dds_create_writer(pp_, topic, qos, nullptr);
    if (topic < 0 || w < 0) throw std::runtime_error(std::string("writer for ") + name);
    return w;
  }
  dds_entity_t Reader(const char* name, const dds_topic_descriptor_t* desc, const dds_qos_t* qos) {
    const dds_entity_t topic = dds_create_topic(pp_, desc, name, nullptr, nullptr);
    const dds_entity_t r = dds_create_reader(pp_, topic, qos, nullptr);
    if (topic < 0 || r < 0) throw std::runtime_error(std::string("reader for ") + name);
    return r;
  }
  template <class T, class F>
  static void Take(dds_entity_t reader, F f) {
    for (;;) {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t n = dds_take(reader, samples, infos, 16, 16);
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) f(*static_cast<const T*>(samples[i]));
      }
      if (n > 0) dds_return_loan(reader, samples, n);
      if (n < 16) return;
    }
  }

  bool humble_ = false;
  dds_entity_t pp_ = 0;
  dds_entity_t odom_ = 0, image_ = 0, joints_ = 0, cmd_vel_ = 0, pan_ = 0;
  std::vector<dds_entity_t> psd_;
};

}  // namespace mbl::ros2::test
