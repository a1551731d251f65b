#include "record/query.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

#include "core/error.h"
#include "record/recorder.h"

namespace mbl::record {

using nlohmann::json;

namespace {

[[noreturn]] void Bad(size_t element, const char* field, const char* problem) {
  throw std::invalid_argument("[" + std::to_string(element) + "]." + field + ": " + problem);
}

json ParseAttachment(std::string_view text) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) throw std::invalid_argument("not valid JSON");
  if (!j.is_array()) throw std::invalid_argument("not a JSON array");
  return j;
}

std::string StringField(const json& e, size_t i, const char* field) {
  const auto it = e.find(field);
  if (it == e.end()) Bad(i, field, "missing");
  if (!it->is_string()) Bad(i, field, "expected a string");
  return it->get<std::string>();
}

int IntField(const json& e, size_t i, const char* field) {
  const auto it = e.find(field);
  if (it == e.end()) Bad(i, field, "missing");
  if (!it->is_number_integer()) Bad(i, field, "expected an integer");
  return it->get<int>();
}

// The text of a number as the writer has it, for the JSON value parsing it would give.
json NumberFromText(std::string_view t) {
  if (t.find_first_of(".eE") == std::string_view::npos) {
    // An integer's text: nlohmann keeps it an integer when it fits 64 bits.
    if (t[0] == '-') {
      int64_t i = 0;
      if (std::from_chars(t.data(), t.data() + t.size(), i).ec == std::errc()) return i;
    } else {
      uint64_t u = 0;
      if (std::from_chars(t.data(), t.data() + t.size(), u).ec == std::errc()) return u;
    }
  }
  double v = 0;
  std::from_chars(t.data(), t.data() + t.size(), v);
  return v;
}

json PoseJson(const Pose2& p) { return json::array({FrameNumber(p.x), FrameNumber(p.y), FrameNumber(p.theta)}); }

const char* StatusText(RuleStatus s) {
  switch (s) {
    case RuleStatus::kZeroWeight: return "zero weight";
    case RuleStatus::kApplicable: return "applicable";
    case RuleStatus::kCompeting: return "competing";
    default: return "chosen";
  }
}

json RuleJson(const WeighedRule& w) {
  json rule = {{"index", w.index},
               {"weight", FrameNumber(w.weight)},
               {"probability", FrameNumber(w.probability)},
               {"status", StatusText(w.status)}};
  if (w.rule) {
    rule["action"] = w.rule->action;
    rule["level"] = w.rule->level;
    rule["text"] = w.rule->text;
  }
  return rule;
}

json DecisionJson(const std::optional<DecisionAt>& d) {
  if (!d) return nullptr;
  json out = {{"frame", d->frame}, {"t", d->time}, {"rule", d->rule}};
  if (d->action) out["action"] = *d->action;
  return out;
}

InputError ReadError(const mcap::McapReader& r, uint64_t log_time, const FrameReadError& e) {
  char at[48];
  std::snprintf(at, sizeof at, " (log time %.3f s)", static_cast<double>(log_time) / 1e9);
  return InputError({r.Name(), 0, 0}, e.what() + std::string(at));
}

}  // namespace

std::vector<RecordedRule> RulesFromJson(std::string_view text) {
  const json j = ParseAttachment(text);
  std::vector<RecordedRule> rules;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_object()) throw std::invalid_argument("[" + std::to_string(i) + "]: expected an object");
    rules.push_back({StringField(j[i], i, "action"), IntField(j[i], i, "level"), StringField(j[i], i, "text")});
  }
  return rules;
}

std::vector<RecordedMonitor> MonitorsFromJson(std::string_view text) {
  const json j = ParseAttachment(text);
  std::vector<RecordedMonitor> monitors;
  for (size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_object()) throw std::invalid_argument("[" + std::to_string(i) + "]: expected an object");
    monitors.push_back({StringField(j[i], i, "name"), StringField(j[i], i, "kind") == "bool", IntField(j[i], i, "slot"),
                        StringField(j[i], i, "unit")});
  }
  return monitors;
}

bool IsDecision(int chosen, const std::vector<RecordedRule>& rules) {
  return chosen >= 0 && !(chosen < static_cast<int>(rules.size()) && rules[chosen].action == "-");
}

bool BoolHeld(const Frame& f, int slot) {
  // The slots FrameToJson writes.
  const size_t slots = f.bool_count > 0 ? static_cast<size_t>(f.bool_count) : f.bools.size() * 64;
  if (slot < 0 || static_cast<size_t>(slot) >= slots || static_cast<size_t>(slot) / 64 >= f.bools.size()) return false;
  return (f.bools[slot / 64] >> (slot % 64)) & 1u;
}

// --- FrameIndex ------------------------------------------------------------------------------

FrameIndex::FrameIndex(const mcap::McapReader& reader) : r_(reader), channel_(0) {
  const mcap::Channel* c = reader.FindChannel(kFrameTopic);
  if (!c) throw InputError({reader.Name(), 0, 0}, "not an MBL recording (no /frame channel)");
  channel_ = c->id;
  // Images have chunks of their own, overlapping the frames' in time; a chunk without message
  // indexes (the last of a cut-off file) may hold frames.
  const auto& chunks = reader.Chunks();
  for (size_t i = 0; i < chunks.size(); ++i) {
    const auto& offsets = chunks[i].message_index_offsets;
    if (offsets.empty() || offsets.contains(channel_)) frame_chunks_.push_back(i);
  }
}

const std::vector<mcap::IndexEntry>& FrameIndex::Entries(size_t chunk) {
  auto it = entries_.find(chunk);
  if (it == entries_.end()) it = entries_.emplace(chunk, r_.MessageIndex(chunk, channel_)).first;
  return it->second;
}

std::optional<FrameIndex::Ref> FrameIndex::AtTime(uint64_t log_time) {
  const auto& chunks = r_.Chunks();
  // The frames' chunks are in time order in our recordings: binary search.
  const auto after = std::upper_bound(frame_chunks_.begin(), frame_chunks_.end(), log_time,
                                      [&](uint64_t t, size_t c) { return t < chunks[c].message_start_time; });
  for (auto it = after; it != frame_chunks_.begin();) {
    const size_t c = *--it;
    const auto& e = Entries(c);
    for (size_t i = e.size(); i-- > 0;) {
      if (e[i].log_time <= log_time) return Ref{c, i};
    }
  }
  return First();
}

std::optional<FrameIndex::Ref> FrameIndex::AtNumber(uint64_t n) {
  uint64_t before = 0;
  for (size_t c = 0; c < r_.Chunks().size(); ++c) {
    const uint64_t count = r_.MessageCountIn(c, channel_);
    if (n < before + count) return Ref{c, static_cast<size_t>(n - before)};
    before += count;
  }
  return std::nullopt;
}

std::optional<FrameIndex::Ref> FrameIndex::First() {
  for (size_t c = 0; c < r_.Chunks().size(); ++c) {
    if (!Entries(c).empty()) return Ref{c, 0};
  }
  return std::nullopt;
}

std::optional<FrameIndex::Ref> FrameIndex::Next(Ref ref) {
  if (ref.entry + 1 < Entries(ref.chunk).size()) return Ref{ref.chunk, ref.entry + 1};
  for (size_t c = ref.chunk + 1; c < r_.Chunks().size(); ++c) {
    if (!Entries(c).empty()) return Ref{c, 0};
  }
  return std::nullopt;
}

std::optional<FrameIndex::Ref> FrameIndex::Previous(Ref ref) {
  if (ref.entry > 0) return Ref{ref.chunk, ref.entry - 1};
  for (size_t c = ref.chunk; c-- > 0;) {
    if (!Entries(c).empty()) return Ref{c, Entries(c).size() - 1};
  }
  return std::nullopt;
}

uint64_t FrameIndex::Count() const {
  const auto& counts = r_.Stats().channel_message_counts;
  const auto it = counts.find(channel_);
  return it == counts.end() ? 0 : it->second;
}

void FrameIndex::Read(Ref ref, Frame& out) {
  const mcap::IndexEntry& e = Entries(ref.chunk)[ref.entry];
  const mcap::Message m = r_.MessageAt(ref.chunk, e.offset);
  try {
    FrameFromJson(m.data, "", out);
  } catch (const FrameReadError& error) {
    throw ReadError(r_, m.log_time, error);
  }
}

void ForEachFrame(const mcap::McapReader& reader, const std::function<bool(const Frame&)>& visit) {
  const mcap::Channel* channel = reader.FindChannel(kFrameTopic);
  if (!channel) throw InputError({reader.Name(), 0, 0}, "not an MBL recording (no /frame channel)");
  Frame frame;
  reader.AllMessages(
      [&](const mcap::Message& m) {
        try {
          FrameFromJson(m.data, "", frame);
        } catch (const FrameReadError& error) {
          throw ReadError(reader, m.log_time, error);
        }
        return visit(frame);
      },
      channel->id);
}

// --- mbl why --time / --frame ----------------------------------------------------------------

std::vector<const WeighedRule*> Explanation::Competing() const {
  std::vector<const WeighedRule*> out;
  for (const WeighedRule& w : applicable) {
    if (w.status == RuleStatus::kCompeting || w.status == RuleStatus::kChosen) out.push_back(&w);
  }
  return out;
}

const WeighedRule* Explanation::Chosen() const {
  const WeighedRule* chosen = nullptr;
  for (const WeighedRule& w : applicable) {
    if (w.status == RuleStatus::kChosen) chosen = &w;
  }
  return chosen;
}

std::optional<DecisionAt> NeighbourDecision(FrameIndex& index, FrameIndex::Ref ref, bool forward,
                                            const std::vector<RecordedRule>& rules, int search) {
  std::optional<FrameIndex::Ref> at = ref;
  Frame f;
  for (int i = 0; i < search; ++i) {
    at = forward ? index.Next(*at) : index.Previous(*at);
    if (!at) return std::nullopt;
    index.Read(*at, f);
    const int chosen = f.decision.chosen;
    if (!IsDecision(chosen, rules)) continue;
    DecisionAt d{f.index, f.time, chosen, std::nullopt};
    if (chosen < static_cast<int>(rules.size())) d.action = rules[chosen].action;
    return d;
  }
  return std::nullopt;
}

Explanation Explain(FrameIndex& index, FrameIndex::Ref ref, const std::vector<RecordedRule>& rules,
                    const std::vector<RecordedMonitor>& monitors, int search) {
  Explanation e;
  index.Read(ref, e.frame);
  const Frame& f = e.frame;
  for (const RecordedMonitor& m : monitors) {
    if (m.boolean) {
      if (BoolHeld(f, m.slot)) e.monitors_held.push_back(m.name);
    } else if (m.slot >= 0 && static_cast<size_t>(m.slot) < f.scalars.size()) {
      e.scalars[m.name] = {f.scalars[m.slot], m.unit};
    }
  }
  const Decision& d = f.decision;
  for (size_t r = 0; r < d.status.size(); ++r) {
    if (d.status[r] == RuleStatus::kNotApplicable) continue;
    const int i = static_cast<int>(r);
    WeighedRule w{i, d.status[r], d.Weight(i), d.Probability(i), std::nullopt};
    if (r < rules.size()) w.rule = rules[r];
    e.applicable.push_back(std::move(w));
  }
  e.previous_decision = NeighbourDecision(index, ref, false, rules, search);
  e.next_decision = NeighbourDecision(index, ref, true, rules, search);
  return e;
}

json ExplanationToJson(const Explanation& e) {
  const Frame& f = e.frame;
  json scalars = json::object();
  for (const auto& [name, s] : e.scalars) scalars[name] = {{"value", FrameNumber(s.value)}, {"unit", s.unit}};
  json applicable = json::array(), competing = json::array(), chosen = nullptr;
  for (const WeighedRule& w : e.applicable) {
    const json rule = RuleJson(w);
    applicable.push_back(rule);
    if (w.status == RuleStatus::kCompeting || w.status == RuleStatus::kChosen) competing.push_back(rule);
    if (w.status == RuleStatus::kChosen) chosen = rule;
  }
  const FrameGoal& g = f.interim;
  const json interim = {{"kind", g.kind},
                        {"heading", FrameNumber(g.heading)},
                        {"point", json::array({FrameNumber(g.point.x), FrameNumber(g.point.y)})},
                        {"action", g.action},
                        {"set_time", FrameNumber(g.set_time)},
                        {"speed", FrameNumber(g.speed)}};
  const json command = {{"v", FrameNumber(f.command.v)},
                        {"omega", FrameNumber(f.command.omega)},
                        {"camera_pan", f.command.camera_pan ? FrameNumber(*f.command.camera_pan) : json(nullptr)}};
  const GoalObservation& seen = f.goal;
  const json goal = {{"visible", seen.visible},
                     {"side", SideName(seen.side)},
                     {"bearing", FrameNumber(seen.bearing)},
                     {"width", FrameNumber(seen.width)},
                     {"pixels", seen.pixels},
                     {"distance", seen.distance ? FrameNumber(*seen.distance) : json(nullptr)},
                     {"time", FrameNumber(seen.time)}};
  const Decision& d = f.decision;
  return {{"frame", f.index},
          {"t", FrameNumber(f.time)},
          {"true_pose", PoseJson(f.true_pose)},
          {"odometry", PoseJson(f.odometry)},
          {"monitors_held", e.monitors_held},
          {"scalars", scalars},
          {"applicable", applicable},
          {"competing", competing},
          {"level", d.chosen >= 0 ? json(d.level) : json(nullptr)},
          {"draw", FrameNumber(d.draw)},
          {"total_weight", FrameNumber(d.total_weight)},
          {"chosen", chosen},
          {"action", f.action},
          {"effect", f.effect},
          {"interim_goal", interim},
          {"command", command},
          {"goal_seen", goal},
          {"status", f.status},
          {"reason", f.reason},
          {"module", f.module},
          {"previous_decision", DecisionJson(e.previous_decision)},
          {"next_decision", DecisionJson(e.next_decision)}};
}

// --- mbl why --rule ---------------------------------------------------------------------------

std::vector<RuleSpan> RuleSpans(const mcap::McapReader& reader, const std::vector<RecordedRule>& rules,
                                const std::vector<bool>& wanted) {
  std::vector<RuleSpan> spans;
  RuleSpan open, dash;
  auto is_dash = [&](int rule) {
    return rule >= 0 && rule < static_cast<int>(rules.size()) && rules[rule].action == "-";
  };
  auto keep = [&](const RuleSpan& span) {
    if (span.rule >= 0 && span.rule < static_cast<int>(wanted.size()) && wanted[span.rule]) spans.push_back(span);
  };
  ForEachFrame(reader, [&](const Frame& f) {
    const int chosen = f.decision.chosen;
    if (is_dash(chosen)) {
      if (chosen != dash.rule) {
        keep(dash);
        dash = {chosen, f.index, f.index, f.time, f.time};
      }
      dash.last_frame = f.index;
      dash.end = f.time;
    } else if (dash.rule >= 0) {
      keep(dash);
      dash = {};
    }
    if (chosen >= 0 && !is_dash(chosen) && chosen != open.rule) {
      keep(open);
      open = {chosen, f.index, f.index, f.time, f.time};
    }
    open.last_frame = f.index;
    open.end = f.time;
    return true;
  });
  keep(open);
  keep(dash);
  std::sort(spans.begin(), spans.end(),
            [](const RuleSpan& a, const RuleSpan& b) { return a.first_frame < b.first_frame; });
  return spans;
}

json RuleSpansToJson(const std::vector<RuleSpan>& spans, const std::vector<RecordedRule>& rules) {
  double total = 0;
  json out = json::array();
  for (const RuleSpan& s : spans) {
    total += s.end - s.start;
    out.push_back({{"rule", s.rule},
                   {"action", rules.at(s.rule).action},
                   {"start_s", s.start},
                   {"end_s", s.end},
                   {"first_frame", s.first_frame},
                   {"last_frame", s.last_frame}});
  }
  return {{"spans", out}, {"total_s", total}};
}

// --- mbl path --------------------------------------------------------------------------------

RecordedPath ExtractPath(const mcap::McapReader& reader) {
  RecordedPath path;
  RecordedPath::Piece piece;
  bool have_colour = false;
  Vec2 last{NAN, NAN};
  auto flush_piece = [&] {
    if (piece.points.empty()) return;
    path.pieces.push_back(std::exchange(piece, {piece.interest, {}}));
  };
  // Rotation on the spot: heading change while the robot stays within 2 cm of where it began.
  Vec2 anchor{NAN, NAN};
  double turned = 0, last_theta = NAN;
  auto flush_turn = [&] {
    if (std::abs(turned) >= DegToRad(20)) path.rotations.push_back({anchor, turned});
    turned = 0;
  };
  ForEachFrame(reader, [&](const Frame& f) {
    const Pose2& p = f.true_pose;
    if (std::isnan(anchor.x) || std::hypot(p.x - anchor.x, p.y - anchor.y) > 0.02) {
      flush_turn();
      anchor = {p.x, p.y};
    } else if (!std::isnan(last_theta)) {
      turned += WrapAngle(p.theta - last_theta);
    }
    last_theta = p.theta;
    if (!have_colour || f.interest != piece.interest) {
      if (!piece.points.empty()) piece.points.push_back({p.x, p.y});  // join the pieces
      flush_piece();
      piece.interest = f.interest;
      have_colour = true;
    }
    if (piece.points.empty() || std::hypot(p.x - last.x, p.y - last.y) >= 0.01) {
      piece.points.push_back({p.x, p.y});
      last = {p.x, p.y};
    }
    if (path.objects.size() < f.objects.size()) path.objects.resize(f.objects.size());
    for (size_t k = 0; k < f.objects.size(); ++k) {
      std::vector<Vec2>& track = path.objects[k];
      const Vec2 at = f.objects[k].Position();
      if (track.empty() || Norm(at - track.back()) >= 0.01) track.push_back(at);
    }
    return true;
  });
  flush_piece();
  flush_turn();
  return path;
}

// --- JSON of frame values --------------------------------------------------------------------

json FrameNumber(double v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // AppendDouble's text
  return NumberFromText({buf, static_cast<size_t>(r.ptr - buf)});
}

json FrameNumber(float v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // the writer's text of a float
  return NumberFromText({buf, static_cast<size_t>(r.ptr - buf)});
}

double FrameDouble(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  double d = v;
  std::from_chars(buf, r.ptr, d);
  return d;
}

json WeightsJson(const Decision& d) {
  json out = json::array();
  for (size_t r = 0; r < d.status.size(); ++r) {
    if (d.status[r] == RuleStatus::kNotApplicable) continue;
    const int i = static_cast<int>(r);
    out.push_back({i, FrameNumber(d.Weight(i)), FrameNumber(d.Probability(i))});
  }
  return out;
}

std::string StatusLetters(const Decision& d) {
  std::string out;
  for (const RuleStatus s : d.status) out += StatusLetter(s);
  return out;
}

}  // namespace mbl::record
