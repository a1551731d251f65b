#pragma once
// Questions about a recording, answered from typed Frames (FrameFromJson): what happened on one
// tick and why (`mbl why`), when a rule was in control (`mbl why --rule`), the path driven
// (`mbl path`). The CLI (src/app/cmd_record.cc) prints the answers; the console's replay
// (src/app/console_replay.cc) reads its frames the same way. A question about one tick reads
// only the chunks it needs, through the chunk and message indexes.
//
// The rule table and the monitors come from the recording's rules.json and monitors.json
// attachments (written by src/app/record_run.cc), parsed by RulesFromJson / MonitorsFromJson.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "record/frame.h"
#include "record/mcap.h"

namespace mbl::record {

/// A rule of the recorded table (rules.json: [{index, action, level, text, ...}]).
struct RecordedRule {
  std::string action;
  int level = 0;
  std::string text;  ///< the rule as the table writes it
};
/// A monitor (monitors.json: [{name, kind, slot, unit, ...}]).
struct RecordedMonitor {
  std::string name;
  bool boolean = false;  ///< kind "bool"; otherwise a scalar
  int slot = 0;
  std::string unit;
};

/// The attachments' JSON; std::invalid_argument naming the element and field that is wrong.
std::vector<RecordedRule> RulesFromJson(std::string_view json);
std::vector<RecordedMonitor> MonitorsFromJson(std::string_view json);

/// A decision: `chosen` is a rule, and not a "-" rule (those continue the running action; the
/// same count as RunResult::decisions).
bool IsDecision(int chosen, const std::vector<RecordedRule>& rules);

/// Whether boolean monitor slot `slot` held on the tick.
bool BoolHeld(const Frame& frame, int slot);

/// A recording's /frame messages by position, through the chunk and message indexes: finding a
/// tick decompresses nothing, reading one decompresses its chunk.
class FrameIndex {
 public:
  /// InputError when the recording has no /frame channel.
  explicit FrameIndex(const mcap::McapReader& reader);

  struct Ref {
    size_t chunk = 0;
    size_t entry = 0;
  };
  /// The last frame at or before `log_time` (the first frame when it is earlier than all).
  std::optional<Ref> AtTime(uint64_t log_time);
  /// Frame number `n` (0 first), counted from the message indexes without decompressing.
  std::optional<Ref> AtNumber(uint64_t n);
  std::optional<Ref> First();
  std::optional<Ref> Next(Ref ref);
  std::optional<Ref> Previous(Ref ref);
  /// The /frame messages the recording's statistics count.
  uint64_t Count() const;

  /// The frame at `ref` into `out` (its map is not read). InputError naming the recording and
  /// the field when the message does not read.
  void Read(Ref ref, Frame& out);

 private:
  const std::vector<mcap::IndexEntry>& Entries(size_t chunk);

  const mcap::McapReader& r_;
  uint16_t channel_;
  std::vector<size_t> frame_chunks_;  // chunks that may hold frames, in file (= their time) order
  std::map<size_t, std::vector<mcap::IndexEntry>> entries_;
};

/// Every /frame message in file order, read into one reused Frame (maps not read); `visit`
/// returns false to stop. InputError naming the recording and the field for a message that
/// does not read.
void ForEachFrame(const mcap::McapReader& reader, const std::function<bool(const Frame&)>& visit);

// --- mbl why --time / --frame --------------------------------------------------------------

/// A rule with a weight on the tick (status z, a, c or C).
struct WeighedRule {
  int index = 0;
  RuleStatus status = RuleStatus::kApplicable;
  double weight = 0;
  double probability = 0;            ///< non-zero for competing and chosen rules
  std::optional<RecordedRule> rule;  ///< unset when the table has no such rule
};

/// The nearest decision before or after a tick.
struct DecisionAt {
  uint64_t frame = 0;
  double time = 0;  ///< s
  int rule = 0;
  std::optional<std::string> action;  ///< unset when the table has no such rule
};

/// Everything `mbl why` says about one tick.
struct Explanation {
  Frame frame;
  std::vector<std::string> monitors_held;  ///< the boolean monitors that held, in monitor order
  struct Scalar {
    float value = 0;
    std::string unit;
  };
  std::map<std::string, Scalar> scalars;  ///< every scalar monitor, by name
  std::vector<WeighedRule> applicable;    ///< by rule index
  std::optional<DecisionAt> previous_decision, next_decision;

  /// The competing rules (the chosen one among them).
  std::vector<const WeighedRule*> Competing() const;
  /// The rule drawn, or nullptr when none competed (the action continues: "-").
  const WeighedRule* Chosen() const;
};

/// Explains the tick at `ref`: its monitors, rules, draw, interim goal and command, and the
/// nearest decisions before and after it (looking at most `search` frames each way).
Explanation Explain(FrameIndex& index, FrameIndex::Ref ref, const std::vector<RecordedRule>& rules,
                    const std::vector<RecordedMonitor>& monitors, int search = 50000);
/// The nearest decision before (forward false) or after `ref`, within `search` frames.
std::optional<DecisionAt> NeighbourDecision(FrameIndex& index, FrameIndex::Ref ref, bool forward,
                                            const std::vector<RecordedRule>& rules, int search = 50000);
/// `mbl why --json`: the frame's values as its /frame message has them.
nlohmann::json ExplanationToJson(const Explanation& e);

// --- mbl why --rule -------------------------------------------------------------------------

/// A run of ticks in which one rule was in control.
struct RuleSpan {
  int rule = -1;
  uint64_t first_frame = 0, last_frame = 0;
  double start = 0, end = 0;  ///< s
};

/// Every span in which a rule with wanted[rule] was in control, by first frame. A rule is in
/// control from the tick it is chosen until another rule is chosen; "-" rules (and ticks where
/// no rule competed) continue the running action, so they leave it in control; a "-" rule's own
/// spans are its runs of consecutive ticks.
std::vector<RuleSpan> RuleSpans(const mcap::McapReader& reader, const std::vector<RecordedRule>& rules,
                                const std::vector<bool>& wanted);
/// `mbl why --rule --json`: {spans: [{rule, action, start_s, end_s, first_frame, last_frame}], total_s}.
nlohmann::json RuleSpansToJson(const std::vector<RuleSpan>& spans, const std::vector<RecordedRule>& rules);

// --- mbl path -------------------------------------------------------------------------------

/// The true path driven, for the path diagram (dissertation Fig. 3.1).
struct RecordedPath {
  /// A stretch of one thread colour: an area of interest was visible (interest) or not. Points
  /// are at least 1 cm apart; a piece ends on the next piece's first point.
  struct Piece {
    bool interest = false;
    std::vector<Vec2> points;  ///< m, world frame
  };
  /// A rotation on the spot: at least 20 degrees of heading change while within 2 cm.
  struct Rotation {
    Vec2 at;            ///< m, where it began
    double turned = 0;  ///< rad, anticlockwise positive
  };
  std::vector<Piece> pieces;
  std::vector<Rotation> rotations;
  /// Each object's true path (Frame::objects, in the scene's order), points at least 1 cm
  /// apart: a pushed box's track (one point for what did not move).
  std::vector<std::vector<Vec2>> objects;
};
RecordedPath ExtractPath(const mcap::McapReader& reader);

// --- JSON of frame values -------------------------------------------------------------------

/// A number as parsing its /frame text gives it: an integer where the shortest text is one
/// ("1", not 1.0), null for non-finite values (which the writer writes as null).
nlohmann::json FrameNumber(double v);
nlohmann::json FrameNumber(float v);
/// A float as the double its shortest text reads as (0.1f: 0.1).
double FrameDouble(float v);
/// The decision's [rule, weight, probability] per rule with a weight, as in the /frame message.
nlohmann::json WeightsJson(const Decision& d);
/// The decision's status letters, as in the /frame message ("nnzaCc").
std::string StatusLetters(const Decision& d);

}  // namespace mbl::record
