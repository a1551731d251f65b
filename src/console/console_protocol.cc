#include "console/console_protocol.h"

#include <chrono>
#include <stdexcept>

#include "record/frame.h"

namespace mbl::console {

Channels AddConsoleChannels(FoxgloveServer& server, bool replay) {
  Channels c;
  c.frame = server.AddChannel({"/frame", "mbl.Frame", record::FrameJsonSchema()});
  c.map = server.AddChannel({"/map", "foxglove.LaserScan", record::LaserScanJsonSchema()});
  c.camera = server.AddChannel({"/camera", "foxglove.RawImage", record::RawImageJsonSchema()});
  c.edges = server.AddChannel({"/edges", "foxglove.RawImage", record::RawImageJsonSchema()});
  const nlohmann::json console_schema = {
      {"type", "object"}, {"title", "mbl.Console"}, {"description", "The MBL console's state (docs/console.md)"}};
  c.console = server.AddChannel({"/console", "mbl.Console", console_schema.dump(), "json", false});
  if (replay) {
    const nlohmann::json timeline_schema = {
        {"type", "object"},
        {"title", "mbl.Timeline"},
        {"description", "Per-frame rule statuses of a recording (docs/console.md)"}};
    c.timeline = server.AddChannel({"/timeline", "mbl.Timeline", timeline_schema.dump(), "json", false});
  }
  return c;
}

double WallTimeMs() {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double, std::milli>(now).count();
}

std::string WithFields(std::string_view json, std::string_view fields) {
  const size_t open = json.find('{');
  const size_t fopen = fields.find('{');
  const size_t fclose = fields.rfind('}');
  if (open == std::string_view::npos || fopen == std::string_view::npos || fclose == std::string_view::npos)
    return std::string(json);
  const std::string_view inner = fields.substr(fopen + 1, fclose - fopen - 1);
  if (inner.find_first_not_of(" \t\r\n") == std::string_view::npos) return std::string(json);
  std::string out(json.substr(0, open + 1));
  out += inner;
  const std::string_view rest = json.substr(open + 1);
  const size_t first = rest.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && rest[first] != '}') out += ',';
  out += rest;
  return out;
}

std::string WithWallTime(std::string_view json, double wall_time_ms) {
  std::string field = "{\"wall_time_ms\":";
  record::AppendDouble(field, wall_time_ms);
  return WithFields(json, field + "}");
}

namespace {

nlohmann::json SupportJson(const std::vector<SupportTerm>& support) {
  nlohmann::json out = nlohmann::json::array();
  for (const SupportTerm& t : support) out.push_back({{"name", t.monitor}, {"value", t.required}});
  return out;
}

}  // namespace

nlohmann::json RulesJson(const RuleTable& table) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < table.size(); ++r) {
    const Rule& rule = table.rule(r);
    out.push_back({{"index", r},
                   {"action", rule.action},
                   {"level", rule.level},
                   {"weight", FormatWeight(rule.weight)},
                   {"text", FormatRule(rule)},
                   {"comment", rule.comment},
                   {"support", SupportJson(rule.support)},
                   {"line", table.line_of(r)}});
  }
  return out;
}

nlohmann::json RulesJsonFromRecording(const nlohmann::json& recorded, const Vocabulary& vocab) {
  nlohmann::json out = nlohmann::json::array();
  if (!recorded.is_array()) return out;
  std::string text;
  for (const auto& r : recorded) text += r.value("text", std::string()) + "\n";
  std::optional<RuleTable> table;
  try {
    table = RuleTable::Parse(text, "rules.json", vocab);
  } catch (const InputError&) {}
  if (table && table->size() == static_cast<int>(recorded.size())) {
    out = RulesJson(*table);
    for (size_t i = 0; i < out.size(); ++i) {
      if (recorded[i].contains("line")) out[i]["line"] = recorded[i]["line"];
    }
    return out;
  }
  for (const auto& r : recorded) {
    out.push_back({{"index", r.value("index", 0)},
                   {"action", r.value("action", std::string())},
                   {"level", r.value("level", 0)},
                   {"weight", ""},
                   {"text", r.value("text", std::string())},
                   {"comment", ""},
                   {"support", nlohmann::json::array()}});
  }
  return out;
}

void EchoBox::Add(std::string line) {
  lines_.push_back(std::move(line));
  while (lines_.size() > max_) lines_.pop_front();
}

nlohmann::json EchoBox::Json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const std::string& l : lines_) out.push_back(l);
  return out;
}

CommandArgs CommandArgs::Parse(std::string_view payload) {
  CommandArgs a;
  a.json_ = nlohmann::json::parse(payload, nullptr, false);
  if (a.json_.is_discarded()) throw std::invalid_argument("command is not valid JSON");
  if (!a.json_.is_object()) throw std::invalid_argument("command is not a JSON object");
  if (!a.json_.contains("cmd") || !a.json_["cmd"].is_string())
    throw std::invalid_argument("command has no string \"cmd\" field");
  a.name_ = a.json_["cmd"].get<std::string>();
  return a;
}

bool CommandArgs::Bool(const char* field) const {
  if (!json_.contains(field) || !json_[field].is_boolean()) {
    throw std::invalid_argument(name_ + ": needs a boolean \"" + field + "\"");
  }
  return json_[field].get<bool>();
}

double CommandArgs::Number(const char* field) const {
  if (!json_.contains(field) || !json_[field].is_number()) {
    throw std::invalid_argument(name_ + ": needs a number \"" + field + "\"");
  }
  return json_[field].get<double>();
}

int64_t CommandArgs::Int(const char* field) const {
  if (!json_.contains(field) || !json_[field].is_number_integer()) {
    throw std::invalid_argument(name_ + ": needs an integer \"" + field + "\"");
  }
  return json_[field].get<int64_t>();
}

std::string CommandArgs::String(const char* field) const {
  if (!json_.contains(field) || !json_[field].is_string()) {
    throw std::invalid_argument(name_ + ": needs a string \"" + field + "\"");
  }
  return json_[field].get<std::string>();
}

std::string CommandArgs::StringOr(const char* field, std::string fallback) const {
  if (!Has(field)) return fallback;
  return String(field);
}

std::vector<SupportTerm> CommandArgs::Support() const {
  std::vector<SupportTerm> out;
  if (!Has("support")) return out;
  const auto& s = json_["support"];
  if (!s.is_array()) throw std::invalid_argument(name_ + ": \"support\" must be a list of {name, value}");
  for (const auto& t : s) {
    if (!t.is_object() || !t.contains("name") || !t["name"].is_string()) {
      throw std::invalid_argument(name_ + ": each support term needs a string \"name\"");
    }
    const bool value =
        t.contains("value")
            ? (t["value"].is_boolean()
                   ? t["value"].get<bool>()
                   : throw std::invalid_argument(name_ + ": a support term's \"value\" must be true or false"))
            : true;
    out.push_back({t["name"].get<std::string>(), value});
  }
  return out;
}

}  // namespace mbl::console
