// libFuzzer target for the .robi parser: any input parses into a sane robot or throws InputError.
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "robot/robot_file.h"
#include "world_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (!mbl::fuzz::AsRead(text)) return 0;
  try {
    const mbl::RobotSpec robot = mbl::ParseRobi(text, "fuzz.robi");
    mbl::fuzz::CheckRobot(robot);
    // The robot in a small room: its PSD beams and camera go through the spatial map.
    static const mbl::WorldModel room = mbl::ParseMaz(" _____\n|     |\n|  S  |\n|_____|\n", "room.maz");
    mbl::WorldModel w = room;
    w.robot = robot;
    mbl::fuzz::CheckSimulates(std::move(w));
  } catch (const mbl::InputError&) {}
  return 0;
}
