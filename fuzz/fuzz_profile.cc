// libFuzzer target for ROS 2 robot profiles (`--robot ros2:FILE`, src/ros2/profile.h). Any input
// is a profile whose every PSD has a reading's source and whose timeouts are positive, or an
// InputError; nothing else.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "ros2/profile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mbl::ros2::Ros2Profile p = mbl::ros2::ParseRos2Profile(text, "fuzz/profile.yaml");
    if (p.scan.empty() && p.psd_topics.size() != p.robot.psds.size()) std::abort();
    if (!(p.start_timeout > 0 && p.odom_timeout > 0 && p.psd_timeout > 0 && p.camera_timeout > 0)) std::abort();
    if (p.cmd_vel.empty() || p.odom.empty()) std::abort();
    if (!p.robot.camera && !p.camera.empty()) std::abort();
  } catch (const mbl::InputError&) {}
  return 0;
}
