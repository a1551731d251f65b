#include "ros2/dds.h"

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <set>
#include <stdexcept>

namespace mbl::ros2 {

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

dds_return_t Check(dds_return_t rc, std::string_view what) {
  if (rc < 0) throw std::runtime_error(std::string(what) + ": " + dds_strretcode(rc));
  return rc;
}

std::string DdsConfig(const DdsOptions& options) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (options.interface.empty() && uri && *uri) return "";
  // Loopback by default: multicast forced on (Linux's lo does not advertise it, but delivers
  // it), as ROS 2 does for ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST, so ROS 2 nodes on this
  // machine and MBL find each other.
  const std::string interface = options.interface.empty()
                                    ? "<NetworkInterface address=\"127.0.0.1\" multicast=\"true\"/>"
                                    : "<NetworkInterface name=\"" + options.interface + "\"/>";
  return "<CycloneDDS><Domain><General><Interfaces>" + interface + "</Interfaces></General><Internal><MaxSampleSize>" +
         std::to_string(options.max_sample_bytes) + "B</MaxSampleSize></Internal></Domain></CycloneDDS>";
}

Participant::Participant(const DdsOptions& options) : domain_(options.domain) {
  if (options.domain > 232)
    throw std::runtime_error("DDS domain " + std::to_string(options.domain) + " is not within 0..232");
  for (char c : options.interface) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_' || c == ':'))
      throw std::runtime_error("network interface '" + options.interface + "' is not a name or an address");
  }
  // A domain's configuration is set once per process, before its first participant.
  static std::mutex mutex;
  static std::set<uint32_t> configured;
  {
    std::lock_guard lock(mutex);
    if (!configured.count(options.domain)) {
      const std::string config = DdsConfig(options);
      if (!config.empty()) {
        const dds_entity_t domain = dds_create_domain(options.domain, config.c_str());
        if (domain < 0 && domain != DDS_RETCODE_PRECONDITION_NOT_MET) Check(domain, "dds_create_domain");
      }
      configured.insert(options.domain);
    }
  }
  participant_ = Entity(Check(dds_create_participant(options.domain, nullptr, nullptr), "dds_create_participant"));
}

std::string TopicName(std::string_view ns, std::string_view name) {
  auto trim = [](std::string_view s) {
    while (!s.empty() && s.front() == '/') s.remove_prefix(1);
    while (!s.empty() && s.back() == '/') s.remove_suffix(1);
    return s;
  };
  std::string topic = "rt/";
  if (!name.empty() && name.front() != '/' && !trim(ns).empty()) (topic += trim(ns)) += '/';
  return topic += trim(name);
}

namespace {

dds_qos_t* MakeQos(Qos qos) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  switch (qos) {
    case Qos::kSensorData:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 5);
      break;
    case Qos::kReliable:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 10);
      break;
    case Qos::kClock:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
  }
  return q;
}

Entity MakeTopic(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type) {
  return Entity(
      Check(dds_create_topic(participant.get(), &type, topic.c_str(), nullptr, nullptr), "dds_create_topic " + topic));
}

/// A reader or writer (`create` is dds_create_reader or dds_create_writer) on `topic` with `qos`.
Entity MakeEndpoint(const Participant& participant, const Entity& topic, Qos qos,
                    dds_entity_t (*create)(dds_entity_t, dds_entity_t, const dds_qos_t*, const dds_listener_t*),
                    const std::string& what) {
  dds_qos_t* q = MakeQos(qos);
  const dds_entity_t e = create(participant.get(), topic.get(), q, nullptr);
  dds_delete_qos(q);
  return Entity(Check(e, what));
}

}  // namespace

namespace detail {

void MakeWriter(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos,
                Entity& topic_entity, Entity& writer) {
  topic_entity = MakeTopic(participant, topic, type);
  writer = MakeEndpoint(participant, topic_entity, qos, dds_create_writer, "dds_create_writer " + topic);
}

void MakeReader(const Participant& participant, const std::string& topic, const dds_topic_descriptor_t& type, Qos qos,
                Entity& topic_entity, Entity& reader) {
  topic_entity = MakeTopic(participant, topic, type);
  reader = MakeEndpoint(participant, topic_entity, qos, dds_create_reader, "dds_create_reader " + topic);
}

int Take(dds_entity_t reader, const std::function<void(const void*, const dds_sample_info_t&)>& f) {
  constexpr int kBatch = 16;
  int total = 0;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = Check(dds_take(reader, samples, infos, kBatch, kBatch), "dds_take");
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) {
        f(samples[i], infos[i]);
        ++total;
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (n < kBatch) return total;
  }
}

bool WaitForAcks(dds_entity_t writer, double seconds) {
  return dds_wait_for_acks(writer, static_cast<dds_duration_t>(seconds * 1e9)) == DDS_RETCODE_OK;
}

int MatchedReaders(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  Check(dds_get_publication_matched_status(writer, &status), "dds_get_publication_matched_status");
  return static_cast<int>(status.current_count);
}

int MatchedWriters(dds_entity_t reader) {
  dds_subscription_matched_status_t status{};
  Check(dds_get_subscription_matched_status(reader, &status), "dds_get_subscription_matched_status");
  return static_cast<int>(status.current_count);
}

}  // namespace detail

const dds_topic_descriptor_t& HumbleRangeType() {
  const dds_topic_descriptor_t& d = humble_sensor_msgs_msg_dds__Range__desc;
  static const dds_topic_descriptor_t renamed{
      d.m_size, d.m_align, d.m_flagset,        d.m_nkeys,      "sensor_msgs::msg::dds_::Range_", d.m_keys, d.m_nops,
      d.m_ops,  d.m_meta,  d.type_information, d.type_mapping, d.restrict_data_representation};
  return renamed;
}

builtin_interfaces_msg_dds__Time_ ToStamp(double seconds) {
  const double whole = std::floor(seconds);
  auto nanos = static_cast<int64_t>(std::llround((seconds - whole) * 1e9));
  auto sec = static_cast<int64_t>(whole);
  if (nanos >= 1000000000) {
    nanos -= 1000000000;
    ++sec;
  }
  return {static_cast<int32_t>(sec), static_cast<uint32_t>(nanos)};
}

double FromStamp(const builtin_interfaces_msg_dds__Time_& stamp) { return stamp.sec + stamp.nanosec * 1e-9; }

double YawOf(const geometry_msgs_msg_dds__Quaternion_& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

geometry_msgs_msg_dds__Quaternion_ YawQuaternion(double yaw) { return {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)}; }

}  // namespace mbl::ros2
