#pragma once
// The console's protocol on top of the Foxglove server (docs/console.md): its channels, the
// /console state's rule, monitor and action lists, the echo box, the operator commands' fields.
// The live and replay sessions (src/app/cmd_console.cc) fill the state; this only knows core
// and record types.
#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "console/foxglove_server.h"
#include "core/action.h"
#include "core/monitor.h"
#include "core/rule.h"

namespace mbl::console {

/// The server channels' ids (0: not advertised).
struct Channels {
  uint32_t frame = 0, map = 0, camera = 0, edges = 0, console = 0, timeline = 0;
};
/// Adds /frame, /map, /camera, /edges, /console (and /timeline when `replay`) to the server.
Channels AddConsoleChannels(FoxgloveServer& server, bool replay);

/// ms since the epoch (the wall clock; for latency measurement only).
double WallTimeMs();
/// `json` (an object's text) with a top-level "wall_time_ms" field added first.
std::string WithWallTime(std::string_view json, double wall_time_ms);
/// `json` (an object) with the members of the object `fields` put first.
std::string WithFields(std::string_view json, std::string_view fields);

/// The /console state's "rules": index, action, level, weight (text), text (the rule line),
/// comment, support [{name, value}].
nlohmann::json RulesJson(const RuleTable& table);
/// The same from a recording's rules.json attachment (index, action, level, text): the weight,
/// comment and support are parsed from each rule's text when `vocab` accepts it.
nlohmann::json RulesJsonFromRecording(const nlohmann::json& recorded, const Vocabulary& vocab);
/// (The state's "monitors" and "actions" are core's MonitorsToJson and ActionsToJson.)

/// The echo box: the latest lines of feedback.
class EchoBox {
 public:
  explicit EchoBox(size_t lines = 100) : max_(lines) {}
  void Add(std::string line);
  nlohmann::json Json() const;

 private:
  size_t max_;
  std::deque<std::string> lines_;
};

/// A command's fields, with human-readable errors (std::invalid_argument) for missing or
/// mistyped ones.
class CommandArgs {
 public:
  /// Parses a /command payload: a JSON object with a string "cmd".
  static CommandArgs Parse(std::string_view payload);
  const std::string& Name() const { return name_; }
  bool Bool(const char* field) const;
  double Number(const char* field) const;
  int64_t Int(const char* field) const;
  std::string String(const char* field) const;
  std::string StringOr(const char* field, std::string fallback) const;
  bool Has(const char* field) const { return json_.contains(field) && !json_[field].is_null(); }
  /// `support`: [{name, value}] as support terms (empty when absent).
  std::vector<SupportTerm> Support() const;

 private:
  std::string name_;
  nlohmann::json json_;
};

}  // namespace mbl::console
