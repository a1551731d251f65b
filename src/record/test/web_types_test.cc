// web/src/types.ts against the messages: the console page's Frame and MapMsg interfaces have
// exactly the fields of FrameJsonSchema() / LaserScanJsonSchema() and of what FrameToJson /
// MapToJson write (nested objects too). Members after a "Live display frames only" comment are
// the live display's extras: allowed, and optional. types.ts is kept by hand; this keeps it honest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "record/frame.h"

namespace mbl::record {
namespace {

struct TsMember {
  std::string name;
  bool optional = false;
  std::string type;
  bool display_only = false;  // after the "Live display frames only" comment
};
using TsMembers = std::vector<TsMember>;
using TsInterfaces = std::map<std::string, TsMembers>;

std::string Trim(std::string_view s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return "";
  return std::string(s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1));
}

// Skips a comment at `i` (returns false when there is none); `text` gets a line comment's text.
bool SkipComment(std::string_view s, size_t& i, std::string* text = nullptr) {
  if (i + 1 >= s.size() || s[i] != '/' || (s[i + 1] != '/' && s[i + 1] != '*')) return false;
  const bool line = s[i + 1] == '/';
  size_t end = s.find(line ? "\n" : "*/", i + 2);
  if (end == std::string_view::npos) end = s.size();
  if (text && line) *text = std::string(s.substr(i, end - i));
  i = line ? end : std::min(end + 2, s.size());
  return true;
}

// The members of an object type's body (the text between its braces).
TsMembers ParseMembers(std::string_view body) {
  TsMembers out;
  std::string member;
  int depth = 0;
  bool display_only = false;
  auto finish = [&] {
    const std::string m = Trim(member);
    member.clear();
    if (m.empty() || m[0] == '[') return;  // an index signature ([extra: string]: unknown)
    size_t n = 0;
    while (n < m.size() && (std::isalnum(static_cast<unsigned char>(m[n])) || m[n] == '_')) ++n;
    TsMember t{m.substr(0, n), false, "", display_only};
    size_t at = n;
    if (at < m.size() && m[at] == '?') {
      t.optional = true;
      ++at;
    }
    if (at < m.size() && m[at] == ':') t.type = Trim(std::string_view(m).substr(at + 1));
    out.push_back(t);
  };
  for (size_t i = 0; i < body.size();) {
    std::string comment;
    if (SkipComment(body, i, &comment)) {
      if (depth == 0 && comment.find("Live display frames only") != std::string::npos) display_only = true;
      continue;
    }
    const char c = body[i++];
    if (c == '{' || c == '[' || c == '(') ++depth;
    if (c == '}' || c == ']' || c == ')') --depth;
    if (c == ';' && depth == 0) {
      finish();
    } else {
      member += c;
    }
  }
  finish();
  return out;
}

// The text between the brace at `open` and its match.
std::string_view Braced(std::string_view s, size_t open) {
  int depth = 0;
  for (size_t i = open; i < s.size();) {
    if (SkipComment(s, i)) continue;
    if (s[i] == '{') ++depth;
    if (s[i] == '}' && --depth == 0) return s.substr(open + 1, i - open - 1);
    ++i;
  }
  return s.substr(open + 1);
}

TsInterfaces ParseInterfaces(std::string_view ts) {
  TsInterfaces out;
  const std::string_view key = "export interface ";
  for (size_t at = ts.find(key); at != std::string_view::npos; at = ts.find(key, at + 1)) {
    const size_t name = at + key.size();
    const size_t open = ts.find('{', name);
    if (open == std::string_view::npos) break;
    out[Trim(ts.substr(name, open - name))] = ParseMembers(Braced(ts, open));
  }
  return out;
}

// The members of a member's type when it is an object type (inline or a named interface), or null.
std::optional<TsMembers> ObjectType(const std::string& type, const TsInterfaces& all) {
  std::string t = type;
  for (const std::string suffix : {"| null", "|null"}) {
    if (t.size() > suffix.size() && t.ends_with(suffix))
      t = Trim(std::string_view(t).substr(0, t.size() - suffix.size()));
  }
  if (!t.empty() && t[0] == '{') return ParseMembers(Braced(t, 0));
  if (const auto it = all.find(t); it != all.end()) return it->second;
  return std::nullopt;
}

// `message` (a message's JSON, or its schema's properties as an object of objects and nulls)
// against an interface's members.
void Compare(const nlohmann::json& message, const TsMembers& members, const std::string& where, const TsInterfaces& all,
             const std::string& noun, std::vector<std::string>& problems) {
  for (const auto& item : message.items()) {
    const std::string& key = item.key();
    const nlohmann::json& value = item.value();
    const auto m = std::find_if(members.begin(), members.end(), [&](const TsMember& t) { return t.name == key; });
    if (m == members.end()) {
      problems.push_back(where + "." + key + " is in the " + noun + " but not in types.ts");
      continue;
    }
    if (m->display_only)
      problems.push_back(where + "." + key + " is in the " + noun + " but types.ts says live display only");
    if (!value.is_object()) continue;
    if (const auto nested = ObjectType(m->type, all)) {
      Compare(value, *nested, where + "." + key, all, noun, problems);
    } else {
      problems.push_back(where + "." + key + " is an object in the " + noun + ", but types.ts has " + m->type);
    }
  }
  for (const TsMember& m : members) {
    if (message.contains(m.name)) continue;
    if (!m.display_only) {
      problems.push_back(where + "." + m.name + " is in types.ts but not in the " + noun);
    } else if (!m.optional) {
      problems.push_back(where + "." + m.name + " is live display only, so it must be optional (" + m.name + "?:)");
    }
  }
}

// A schema's properties as an object: nested properties as objects, other fields as null.
nlohmann::json Properties(const nlohmann::json& schema) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [key, property] : schema["properties"].items()) {
    out[key] = property.contains("properties") ? Properties(property) : nlohmann::json(nullptr);
  }
  return out;
}

// A frame with every optional part present (objects, the camera, the goal's distance, a camera command).
Frame Full() {
  Frame f;
  f.objects = {{1, 2, 0.5}};
  f.psd = {{0.1, 0.5}};
  f.camera = FrameCamera{
      0.1, 1, 0, 0, 160, 120, CameraNoiseDraws{1.01f, 7, 0.5f}, CameraView{{1, 2}, 0.1, 0.5, -0.1}, {{1, 1, 0}}, true};
  f.goal.distance = 1;
  f.command.camera_pan = 0.2;
  f.decision.status = {RuleStatus::kChosen};
  f.decision.SetWeight(0, 1);
  f.decision.total_weight = 1;
  f.decision.chosen = 0;
  return f;
}

std::vector<std::string> Problems(std::string_view types_ts) {
  const TsInterfaces all = ParseInterfaces(types_ts);
  std::vector<std::string> problems;
  for (const char* name : {"Frame", "MapMsg"}) {
    if (!all.count(name)) problems.push_back(std::string("types.ts has no interface ") + name);
  }
  if (!problems.empty()) return problems;
  std::string frame, map;
  FrameToJson(Full(), frame);
  MapToJson(Full(), map);
  Compare(nlohmann::json::parse(frame), all.at("Frame"), "Frame", all, "message", problems);
  Compare(Properties(nlohmann::json::parse(FrameJsonSchema())), all.at("Frame"), "Frame", all, "schema", problems);
  Compare(nlohmann::json::parse(map), all.at("MapMsg"), "MapMsg", all, "message", problems);
  Compare(Properties(nlohmann::json::parse(LaserScanJsonSchema())), all.at("MapMsg"), "MapMsg", all, "schema",
          problems);
  return problems;
}

std::string TypesTs() {
  std::ifstream in(std::string(MBL_SOURCE_DIR) + "/web/src/types.ts", std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

TEST(RecordWebTypes, TypesTsHasTheMessagesFields) {
  const std::string ts = TypesTs();
  ASSERT_FALSE(ts.empty()) << "no web/src/types.ts";
  const TsInterfaces all = ParseInterfaces(ts);
  ASSERT_TRUE(all.count("Frame"));
  EXPECT_GE(all.at("Frame").size(), 17u);
  EXPECT_EQ(Problems(ts), std::vector<std::string>{}) << Joined(Problems(ts));
}

std::string Without(std::string text, const std::string& what) {
  const size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  return at == std::string::npos ? text : text.erase(at, what.size());
}

TEST(RecordWebTypes, AFieldMissingOnEitherSideIsFound) {
  const std::string ts = TypesTs();
  EXPECT_EQ(Joined(Problems(Without(ts, "  pixels: number;\n"))),
            "Frame.goal.pixels is in the message but not in types.ts\n");
  EXPECT_EQ(Joined(Problems(Without(ts, "  reason: string;\n"))),
            "Frame.reason is in the message but not in types.ts\nFrame.reason is in the schema but not in types.ts\n");
  EXPECT_EQ(
      Joined(Problems(Without(ts, "  unknown: string; // '1' = unknown\n"))),
      "MapMsg.unknown is in the message but not in types.ts\nMapMsg.unknown is in the schema but not in types.ts\n");
  std::string extra = ts;
  extra.insert(extra.find("  interest: boolean;\n"), "  interest_seen: number;\n");
  EXPECT_EQ(Joined(Problems(extra)),
            "Frame.interest_seen is in types.ts but not in the message\n"
            "Frame.interest_seen is in types.ts but not in the schema\n");
  extra = ts;
  extra.replace(extra.find("command: { v: number;"), 21, "command: { v: number; w: number;");
  EXPECT_EQ(Joined(Problems(extra)), "Frame.command.w is in types.ts but not in the message\n");
  // Display-only extras after the comment are fine when optional, and only then.
  extra = ts;
  extra.replace(extra.find("wall_time_ms?:"), 14, "wall_time_ms:");
  EXPECT_EQ(Joined(Problems(extra)),
            "Frame.wall_time_ms is live display only, so it must be optional (wall_time_ms?:)\n"
            "Frame.wall_time_ms is live display only, so it must be optional (wall_time_ms?:)\n");
}

}  // namespace
}  // namespace mbl::record
