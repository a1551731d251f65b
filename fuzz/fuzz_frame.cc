// libFuzzer target for the frame reader (record::FrameFromJson): any /frame text and /map message
// (JSON or CDR) reads or throws FrameReadError, nothing else; and what reads writes messages that
// read back to themselves. The input is the /frame text, then optionally a newline and the /map
// message.
#include <cstdint>
#include <string>
#include <string_view>

#include "record/frame.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t newline = input.find('\n');
  const std::string_view frame_json = input.substr(0, newline);
  const std::string_view map_json = newline == std::string_view::npos ? std::string_view() : input.substr(newline + 1);
  mbl::record::Frame frame;
  try {
    mbl::record::FrameFromJson(frame_json, map_json, frame);
  } catch (const mbl::record::FrameReadError&) {
    return 0;
  }
  std::string text;
  mbl::record::FrameToJson(frame, text);
  for (const bool cdr : {false, true}) {
    const auto write_map = [cdr](const mbl::record::Frame& f, std::string& out) {
      if (cdr) {
        mbl::record::MapToCdr(f, out);
      } else {
        mbl::record::MapToJson(f, out);
      }
    };
    std::string map;
    if (!map_json.empty()) write_map(frame, map);
    mbl::record::Frame again;
    mbl::record::FrameFromJson(text, map, again);  // throws (a crash for the fuzzer) when it does not read
    std::string text2, map2;
    mbl::record::FrameToJson(again, text2);
    if (!map.empty()) write_map(again, map2);
    if (text2 != text || map2 != map) __builtin_trap();
  }
  return 0;
}
