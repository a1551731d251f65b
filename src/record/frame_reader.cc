// FrameFromJson: /frame and /map messages back into Frames. A small strict JSON reader that
// fills the Frame as it goes: the queries (record/query.h) read every frame of a recording, so
// no document tree, and no allocation once `out` has grown to the recording's sizes.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "record/frame.h"

namespace mbl::record {

namespace {

constexpr int kMaxDepth = 64;  // of skipped values: deeper is no frame of ours (and no stack overflow)

class Cursor {
 public:
  Cursor(std::string_view text, const char* topic)
      : p_(text.data()), begin_(text.data()), end_(text.data() + text.size()), topic_(topic) {}

  // --- errors: the path of the value being read, then the problem ---

  [[noreturn]] void Fail(std::string_view problem) const {
    const std::string field = Path();
    throw FrameReadError(
        field, std::string(topic_) + " message: " + (field.empty() ? "" : field + ": ") + std::string(problem));
  }
  [[noreturn]] void Syntax(std::string_view expected) const {
    const std::string at = p_ < end_ ? "'" + std::string(1, *p_) + "'" : std::string("the end");
    Fail("not JSON: byte " + std::to_string(p_ - begin_) + ": expected " + std::string(expected) + ", found " + at);
  }
  // A frame nests 4 deep; deeper segments (in skipped values) are counted, not kept.
  void Push(std::string_view key) {
    if (depth_ < path_.size()) path_[depth_] = {key, 0};
    ++depth_;
  }
  void Push(size_t index) {
    if (depth_ < path_.size()) path_[depth_] = {{}, index};
    ++depth_;
  }
  void Pop() { --depth_; }

  // --- structure ---

  void Ws() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
  }
  bool Consume(char c) {
    Ws();
    if (p_ < end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }
  void Expect(char c, const char* what) {
    if (!Consume(c)) Syntax(what);
  }
  bool Null() {
    Ws();
    if (end_ - p_ >= 4 && std::memcmp(p_, "null", 4) == 0) {
      p_ += 4;
      return true;
    }
    return false;
  }
  void End() {
    Ws();
    if (p_ != end_) Syntax("the end of the message");
  }

  /// An object with the fields `names` (all required, any order; others are skipped):
  /// `read(i)` reads the value of names[i].
  template <size_t N, typename Read>
  /// An object of the fields `names` (others are skipped); each is required unless its bit is
  /// set in `optional` (fields newer recordings have).
  void Object(const std::array<std::string_view, N>& names, Read&& read, uint32_t optional = 0) {
    static_assert(N <= 32);
    Ws();
    if (p_ >= end_ || *p_ != '{') Fail(p_ < end_ ? "expected an object" : "missing value");
    ++p_;
    uint32_t seen = 0;
    if (!Consume('}')) {
      do {
        const std::string_view key = String();
        Expect(':', "':'");
        size_t i = 0;
        while (i < N && names[i] != key) ++i;
        if (i == N) {
          Skip(0);
          continue;
        }
        Push(names[i]);
        read(i);
        Pop();
        seen |= 1u << i;
      } while (Consume(','));
      Expect('}', "',' or '}'");
    }
    for (size_t i = 0; i < N; ++i) {
      if (!(seen & (1u << i)) && !(optional & (1u << i))) {
        Push(names[i]);
        Fail("missing");
      }
    }
  }
  /// An array: `item(i)` reads element i. Returns the number of elements.
  template <typename Item>
  size_t Array(Item&& item) {
    Ws();
    if (p_ >= end_ || *p_ != '[') Fail("expected an array");
    ++p_;
    size_t n = 0;
    if (Consume(']')) return 0;
    do {
      Push(n);
      item(n);
      Pop();
      ++n;
    } while (Consume(','));
    Expect(']', "',' or ']'");
    return n;
  }
  /// An array of exactly `count` elements.
  template <typename Item>
  void Array(size_t count, Item&& item) {
    const size_t n = Array([&](size_t i) {
      if (i >= count) Fail("expected " + std::to_string(count) + " elements");
      item(i);
    });
    if (n != count) Fail("expected " + std::to_string(count) + " elements, found " + std::to_string(n));
  }

  // --- values ---

  /// A number; `if_null` for JSON null (the writer's text for non-finite doubles).
  double Double(double if_null = std::numeric_limits<double>::quiet_NaN()) {
    if (Null()) return if_null;
    const std::string_view t = Number();
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc()) Fail("number out of range");
    return v;
  }
  std::optional<double> OptionalDouble() {
    if (Null()) return std::nullopt;
    return Double();
  }
  float Float() {
    if (Null()) return std::numeric_limits<float>::quiet_NaN();
    const std::string_view t = Number();
    float v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);  // as the writer's to_chars(float)
    if (r.ec != std::errc()) Fail("number out of range");
    return v;
  }
  int64_t Int(int64_t min = std::numeric_limits<int64_t>::min(), int64_t max = std::numeric_limits<int64_t>::max()) {
    bool integral = false;
    const std::string_view t = Number(&integral, "expected an integer");
    if (!integral) Fail("expected an integer");
    int64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (r.ec != std::errc() || v < min || v > max) Fail("integer out of range");
    return v;
  }
  uint64_t UInt() {
    bool integral = false;
    const std::string_view t = Number(&integral, "expected an integer >= 0");
    if (!integral || t[0] == '-') Fail("expected an integer >= 0");
    uint64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    // The writer writes these as int64.
    if (r.ec != std::errc() || v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
      Fail("integer out of range");
    return v;
  }
  int32_t Int32() {
    return static_cast<int32_t>(Int(std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()));
  }
  bool Bool() {
    Ws();
    if (end_ - p_ >= 4 && std::memcmp(p_, "true", 4) == 0) {
      p_ += 4;
      return true;
    }
    if (end_ - p_ >= 5 && std::memcmp(p_, "false", 5) == 0) {
      p_ += 5;
      return false;
    }
    Fail("expected true or false");
  }
  /// A string's text: a view of the message when it has no escapes, else of a decoded copy
  /// (valid until the next string).
  std::string_view String() {
    Ws();
    if (p_ >= end_ || *p_ != '"') Fail("expected a string");
    const char* start = ++p_;
    while (p_ < end_ && *p_ != '"' && *p_ != '\\' && static_cast<unsigned char>(*p_) >= 0x20) ++p_;
    if (p_ < end_ && *p_ == '"') return {start, static_cast<size_t>(p_++ - start)};
    scratch_.assign(start, p_);
    while (p_ < end_ && *p_ != '"') {
      const char c = *p_++;
      if (static_cast<unsigned char>(c) < 0x20) {
        --p_;
        Syntax("no control character in a string");
      }
      if (c != '\\') {
        scratch_ += c;
        continue;
      }
      if (p_ >= end_) break;
      switch (const char e = *p_++) {
        case '"':
        case '\\':
        case '/': scratch_ += e; break;
        case 'b': scratch_ += '\b'; break;
        case 'f': scratch_ += '\f'; break;
        case 'n': scratch_ += '\n'; break;
        case 'r': scratch_ += '\r'; break;
        case 't': scratch_ += '\t'; break;
        case 'u': AppendUtf8(CodePoint()); break;
        default: --p_; Syntax("an escape (\\\", \\\\, \\/, \\b, \\f, \\n, \\r, \\t, \\u)");
      }
    }
    if (p_ >= end_) Syntax("'\"'");
    ++p_;
    return scratch_;
  }
  void String(std::string& out) { out.assign(String()); }

  /// Any value (a field the reader does not know).
  void Skip(int depth) {
    if (depth > kMaxDepth) Fail("nested too deeply");
    Ws();
    if (p_ >= end_) Fail("missing value");
    switch (*p_) {
      case '{':
        ++p_;
        if (Consume('}')) return;
        do {
          String();
          Expect(':', "':'");
          Skip(depth + 1);
        } while (Consume(','));
        Expect('}', "',' or '}'");
        return;
      case '[':
        ++p_;
        if (Consume(']')) return;
        do {
          Skip(depth + 1);
        } while (Consume(','));
        Expect(']', "',' or ']'");
        return;
      case '"': String(); return;
      case 't':
      case 'f': Bool(); return;
      case 'n':
        if (!Null()) Syntax("a value");
        return;
      default:
        if (*p_ != '-' && (*p_ < '0' || *p_ > '9')) Syntax("a value");
        Number();
        return;
    }
  }

 private:
  struct Segment {
    std::string_view key;  // empty: an array index
    size_t index;
  };

  std::string Path() const {
    std::string out;
    for (size_t i = 0; i < std::min(depth_, path_.size()); ++i) {
      const Segment& s = path_[i];
      if (s.key.empty()) {
        out += '[' + std::to_string(s.index) + ']';
      } else {
        if (!out.empty()) out += '.';
        out += s.key;
      }
    }
    return out;
  }

  // A JSON number's text (-?digits(.digits)?([eE][+-]?digits)?).
  std::string_view Number(bool* integral = nullptr, const char* expected = "expected a number") {
    Ws();
    const char* start = p_;
    auto digits = [&] {
      const char* d = p_;
      while (p_ < end_ && *p_ >= '0' && *p_ <= '9') ++p_;
      return p_ > d;
    };
    if (p_ < end_ && *p_ == '-') ++p_;
    if (!digits()) {
      p_ = start;
      Fail(p_ < end_ ? expected : "missing value");
    }
    bool whole = true;
    if (p_ < end_ && *p_ == '.') {
      ++p_;
      whole = false;
      if (!digits()) Syntax("a digit");
    }
    if (p_ < end_ && (*p_ == 'e' || *p_ == 'E')) {
      ++p_;
      whole = false;
      if (p_ < end_ && (*p_ == '+' || *p_ == '-')) ++p_;
      if (!digits()) Syntax("a digit");
    }
    if (integral) *integral = whole;
    return {start, static_cast<size_t>(p_ - start)};
  }

  uint32_t Hex4() {
    if (end_ - p_ < 4) Syntax("four hex digits");
    uint32_t v = 0;
    const auto r = std::from_chars(p_, p_ + 4, v, 16);
    if (r.ptr != p_ + 4) Syntax("four hex digits");
    p_ += 4;
    return v;
  }
  uint32_t CodePoint() {
    uint32_t c = Hex4();
    if (c >= 0xD800 && c < 0xDC00 && end_ - p_ >= 6 && p_[0] == '\\' && p_[1] == 'u') {
      const char* back = p_;
      p_ += 2;
      const uint32_t low = Hex4();
      if (low >= 0xDC00 && low < 0xE000) return 0x10000 + ((c - 0xD800) << 10) + (low - 0xDC00);
      p_ = back;
    }
    if (c >= 0xD800 && c < 0xE000) c = 0xFFFD;  // a lone surrogate
    return c;
  }
  void AppendUtf8(uint32_t c) {
    if (c < 0x80) {
      scratch_ += static_cast<char>(c);
    } else if (c < 0x800) {
      scratch_ += static_cast<char>(0xC0 | c >> 6);
      scratch_ += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      scratch_ += static_cast<char>(0xE0 | c >> 12);
      scratch_ += static_cast<char>(0x80 | (c >> 6 & 0x3F));
      scratch_ += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      scratch_ += static_cast<char>(0xF0 | c >> 18);
      scratch_ += static_cast<char>(0x80 | (c >> 12 & 0x3F));
      scratch_ += static_cast<char>(0x80 | (c >> 6 & 0x3F));
      scratch_ += static_cast<char>(0x80 | (c & 0x3F));
    }
  }

  const char* p_;
  const char* begin_;
  const char* end_;
  const char* topic_;
  std::array<Segment, 8> path_;
  size_t depth_ = 0;
  std::string scratch_;
};

void ReadPose(Cursor& c, Pose2& p) {
  c.Array(3, [&](size_t i) { (i == 0 ? p.x : i == 1 ? p.y : p.theta) = c.Double(); });
}

// Bounded as the noise model draws them: they index its table and size its blur.
void ReadNoiseDraws(Cursor& c, CameraNoiseDraws& n) {
  static constexpr std::array<std::string_view, 3> kNames = {"gain", "offset", "smear"};
  c.Object(kNames, [&](size_t i) {
    switch (i) {
      case 0:
        n.gain = c.Float();
        if (!(n.gain >= 0 && std::isfinite(n.gain))) c.Fail("expected a gain >= 0");
        break;
      case 1: n.offset = static_cast<uint32_t>(c.Int(0, 0xffff)); break;
      case 2:
        n.smear = c.Float();
        if (!(n.smear >= 0 && n.smear <= 32)) c.Fail("expected a smear of 0..32 px");
        break;
    }
  });
}

void ReadView(Cursor& c, FrameCamera& k) {
  static constexpr std::array<std::string_view, 6> kNames = {"x", "y", "height", "yaw", "tilt", "objects"};
  CameraView& v = k.view.emplace();
  k.objects.clear();
  c.Object(kNames, [&](size_t i) {
    switch (i) {
      case 0: v.position.x = c.Double(); break;
      case 1: v.position.y = c.Double(); break;
      case 2: v.height = c.Double(); break;
      case 3: v.yaw = c.Double(); break;
      case 4: v.tilt = c.Double(); break;
      case 5: c.Array([&](size_t) { ReadPose(c, k.objects.emplace_back()); }); break;
    }
  });
}

void ReadCamera(Cursor& c, std::optional<FrameCamera>& camera) {
  if (c.Null()) {
    camera.reset();
    return;
  }
  FrameCamera& k = camera.emplace();
  static constexpr std::array<std::string_view, 9> kNames = {"time",   "index", "pan",  "tilt", "width",
                                                             "height", "noise", "view", "edges"};
  c.Object(
      kNames,
      [&](size_t i) {
        switch (i) {
          case 0: k.time = c.Double(); break;
          case 1: k.index = c.UInt(); break;
          case 2: k.pan = c.Double(); break;
          case 3: k.tilt = c.Double(); break;
          case 4: k.width = c.Int32(); break;
          case 5: k.height = c.Int32(); break;
          case 6: ReadNoiseDraws(c, k.noise.emplace()); break;
          case 7: ReadView(c, k); break;
          case 8: k.edges = c.Bool(); break;
        }
      },
      // Only from a simulated camera (with noise, for the draws), with edges, and not in older
      // recordings.
      1u << 6 | 1u << 7 | 1u << 8);
}

void ReadGoal(Cursor& c, GoalObservation& g) {
  static constexpr std::array<std::string_view, 7> kNames = {"visible", "side",     "bearing", "width",
                                                             "pixels",  "distance", "time"};
  c.Object(kNames, [&](size_t i) {
    switch (i) {
      case 0: g.visible = c.Bool(); break;
      case 1: {
        const std::string_view side = c.String();
        bool found = false;
        for (const Side s : {Side::kLeft, Side::kAhead, Side::kRight}) {
          if (side == SideName(s)) {
            g.side = s;
            found = true;
          }
        }
        if (!found) c.Fail("expected left, ahead or right");
        break;
      }
      case 2: g.bearing = c.Double(); break;
      case 3: g.width = c.Double(); break;
      case 4: g.pixels = c.Int32(); break;
      case 5: g.distance = c.OptionalDouble(); break;
      case 6: g.time = c.Double(); break;
    }
  });
}

void ReadBools(Cursor& c, Frame& f) {
  const std::string_view bits = c.String();
  f.bool_count = static_cast<int>(bits.size());
  f.bools.assign((bits.size() + 63) / 64, 0);
  for (size_t slot = 0; slot < bits.size(); ++slot) {
    if (bits[slot] != '0' && bits[slot] != '1') c.Fail("expected '0' or '1' per boolean slot");
    if (bits[slot] == '1') f.bools[slot / 64] |= uint64_t{1} << (slot % 64);
  }
}

struct WeightEntry {
  int64_t rule;
  double weight;
};

void ReadDecision(Cursor& c, Frame& f, std::vector<WeightEntry>& weights) {
  Decision& d = f.decision;
  std::optional<int> level;
  weights.clear();
  static constexpr std::array<std::string_view, 9> kNames = {"draw",         "chosen", "action",  "level", "competing",
                                                             "total_weight", "status", "weights", "effect"};
  f.effect = true;  // recordings from before it was kept
  c.Object(
      kNames,
      [&](size_t i) {
        switch (i) {
          case 0: d.draw = c.Double(); break;
          case 1: d.chosen = static_cast<int>(c.Int(-1, std::numeric_limits<int>::max())); break;
          case 2: c.String(f.action); break;
          case 3:
            if (c.Null()) {
              level.reset();
            } else {
              level = c.Int32();
            }
            break;
          case 4: d.competing = c.Int32(); break;
          case 5: d.total_weight = c.Double(); break;
          case 6: {
            const std::string_view letters = c.String();
            d.status.resize(letters.size());
            for (size_t r = 0; r < letters.size(); ++r) {
              switch (letters[r]) {
                case 'n': d.status[r] = RuleStatus::kNotApplicable; break;
                case 'z': d.status[r] = RuleStatus::kZeroWeight; break;
                case 'a': d.status[r] = RuleStatus::kApplicable; break;
                case 'c': d.status[r] = RuleStatus::kCompeting; break;
                case 'C': d.status[r] = RuleStatus::kChosen; break;
                default: c.Fail("rule " + std::to_string(r) + ": expected a status letter n, z, a, c or C");
              }
            }
            break;
          }
          case 7:
            c.Array([&](size_t) {
              WeightEntry& w = weights.emplace_back();
              c.Array(3, [&](size_t k) {
                if (k == 0) w.rule = c.Int(0, std::numeric_limits<int>::max());
                if (k == 1) w.weight = c.Double();
                if (k == 2) (void)c.Double();  // the probability: weight / total_weight again
              });
            });
            break;
          case 8: f.effect = c.Bool(); break;
        }
      },
      1u << 8);
  // Checks that need more than one field (the path is at "decision").
  if (d.chosen >= 0 && !level) {
    c.Push("level");
    c.Fail("expected an integer (a rule was chosen)");
  }
  d.level = level.value_or(0);
  c.Push("weights");
  size_t next = 0;  // every rule with a status other than n has an entry, in rule order
  for (size_t i = 0; i < weights.size(); ++i) {
    const int64_t r = weights[i].rule;
    while (next < d.status.size() && d.status[next] == RuleStatus::kNotApplicable) ++next;
    if (next >= d.status.size() || r != static_cast<int64_t>(next)) {
      c.Push(i);
      if (r >= static_cast<int64_t>(d.status.size()) ||
          d.status[static_cast<size_t>(r)] == RuleStatus::kNotApplicable) {
        c.Fail("rule " + std::to_string(r) + " has no weight (its status is n or it is past the status)");
      }
      c.Fail("rule " + std::to_string(r) + " out of order (expected " +
             (next < d.status.size() ? "rule " + std::to_string(next) : std::string("no more rules")) + ")");
    }
    d.SetWeight(static_cast<int>(r), weights[i].weight);
    ++next;
  }
  while (next < d.status.size() && d.status[next] == RuleStatus::kNotApplicable) ++next;
  if (next < d.status.size())
    c.Fail("no entry for rule " + std::to_string(next) + " (status " + StatusLetter(d.status[next]) + ")");
  c.Pop();
  d.candidates.clear();
  for (size_t r = 0; r < d.status.size(); ++r) {
    if (d.status[r] == RuleStatus::kCompeting || d.status[r] == RuleStatus::kChosen)
      d.candidates.push_back(static_cast<int>(r));
  }
}

void ReadInterim(Cursor& c, FrameGoal& g) {
  static constexpr std::array<std::string_view, 6> kNames = {"kind", "heading", "point", "action", "set_time", "speed"};
  c.Object(kNames, [&](size_t i) {
    switch (i) {
      case 0: c.String(g.kind); break;
      case 1: g.heading = c.Double(); break;
      case 2: c.Array(2, [&](size_t k) { (k == 0 ? g.point.x : g.point.y) = c.Double(); }); break;
      case 3: c.String(g.action); break;
      case 4: g.set_time = c.Double(); break;
      case 5: g.speed = c.Double(); break;
    }
  });
}

void ReadCommand(Cursor& c, Command& command) {
  static constexpr std::array<std::string_view, 3> kNames = {"v", "omega", "camera_pan"};
  c.Object(kNames, [&](size_t i) {
    switch (i) {
      case 0: command.v = c.Double(); break;
      case 1: command.omega = c.Double(); break;
      case 2: command.camera_pan = c.OptionalDouble(); break;
    }
  });
}

void ReadFrame(std::string_view text, Frame& f) {
  Cursor c(text, "/frame");
  thread_local std::vector<WeightEntry> weights;  // kept between frames: no allocation per frame
  static constexpr std::array<std::string_view, 20> kNames = {
      "frame", "t",       "true_pose", "odometry", "psd",     "camera_pan", "ticks",  "camera", "interest", "goal",
      "bools", "scalars", "decision",  "interim",  "command", "status",     "reason", "module", "belief",   "objects"};
  f.module.clear();     // recordings from before it was kept
  f.objects.clear();    // scenes without objects, and recordings from before they were kept
  bool belief = false;  // (recordings from before the Localizer: the belief was the odometry)
  c.Object(
      kNames,
      [&](size_t i) {
        switch (i) {
          case 0: f.index = c.UInt(); break;
          case 1: f.time = c.Double(); break;
          case 2: ReadPose(c, f.true_pose); break;
          case 3: ReadPose(c, f.odometry); break;
          case 4:
            f.psd.clear();
            c.Array([&](size_t) {
              PsdReading& p = f.psd.emplace_back();
              // The writer's null for a distance is +infinity: nothing within range.
              c.Array(2, [&](size_t k) { (k == 0 ? p.time : p.distance) = c.Double(k == 0 ? NAN : INFINITY); });
            });
            break;
          case 5: f.camera_pan = c.Double(); break;
          case 6: c.Array(2, [&](size_t k) { (k == 0 ? f.ticks_left : f.ticks_right) = c.Int(); }); break;
          case 7: ReadCamera(c, f.camera); break;
          case 8: f.interest = c.Bool(); break;
          case 9: ReadGoal(c, f.goal); break;
          case 10: ReadBools(c, f); break;
          case 11:
            f.scalars.clear();
            c.Array([&](size_t) { f.scalars.push_back(c.Float()); });
            break;
          case 12: ReadDecision(c, f, weights); break;
          case 13: ReadInterim(c, f.interim); break;
          case 14: ReadCommand(c, f.command); break;
          case 15: c.String(f.status); break;
          case 16: c.String(f.reason); break;
          case 17: c.String(f.module); break;
          case 18:
            ReadPose(c, f.belief);
            belief = true;
            break;
          case 19: c.Array([&](size_t) { ReadPose(c, f.objects.emplace_back()); }); break;
        }
      },
      (1u << 17) | (1u << 18) | (1u << 19));
  c.End();
  if (!belief) f.belief = f.odometry;
}

template <typename T>
void ReadBins(Cursor& c, Bins<T>& bins, int64_t min, int64_t max) {
  c.Array(kBins, [&](size_t i) { bins[i] = static_cast<T>(c.Int(min, max)); });
}

void ReadMap(std::string_view text, Frame& f) {
  Cursor c(text, "/map");
  FrameMap& m = f.map;
  uint64_t frame = 0;
  constexpr int64_t kMin = std::numeric_limits<int32_t>::min(), kMax = std::numeric_limits<int32_t>::max();
  // timestamp, frame_id, pose and the angles are foxglove.LaserScan's: the frame's time and constants.
  static constexpr std::array<std::string_view, 7> kNames = {"ranges",        "intensities", "frame",  "age_mm",
                                                             "accessible_mm", "interest_mm", "unknown"};
  c.Object(kNames, [&](size_t i) {
    switch (i) {
      case 0:
        c.Array(kBins, [&](size_t b) {
          // m with at most three decimals (whole mm): the writer's mm / 1000.
          const double mm = std::round(c.Double() * 1000);
          if (!(mm >= 0 && mm <= static_cast<double>(kMax))) c.Fail("expected a range >= 0 m");
          m.range_mm[b] = static_cast<int32_t>(mm);
        });
        break;
      case 1: ReadBins(c, m.source, 0, 9); break;  // one digit, as written
      case 2: frame = c.UInt(); break;
      case 3: ReadBins(c, m.age_mm, kMin, kMax); break;
      case 4: ReadBins(c, m.accessible_mm, kMin, kMax); break;
      case 5: ReadBins(c, m.interest_mm, kMin, kMax); break;
      case 6: {
        const std::string_view digits = c.String();
        if (digits.size() != static_cast<size_t>(kBins)) c.Fail("expected " + std::to_string(kBins) + " digits");
        for (int b = 0; b < kBins; ++b) {
          if (digits[b] < '0' || digits[b] > '9') c.Fail("expected a digit per bin");
          m.unknown[b] = static_cast<uint8_t>(digits[b] - '0');
        }
        break;
      }
    }
  });
  c.End();
  if (frame != f.index) {
    c.Push("frame");
    c.Fail(std::to_string(frame) + " is not the /frame message's frame " + std::to_string(f.index));
  }
  // The writer's 0 m is nothing sensed (source none, kNothingMm) unless a sensor gave the bin.
  for (int b = 0; b < kBins; ++b) {
    if (m.range_mm[b] == 0 && m.source[b] == 0) m.range_mm[b] = kNothingMm;
  }
}

}  // namespace

void FrameFromJson(std::string_view frame_json, std::string_view map_json, Frame& out) {
  ReadFrame(frame_json, out);
  if (map_json.empty()) {
    out.map = FrameMap{};
  } else if (map_json.front() == '{') {  // JSON (older recordings); CDR starts with a zero byte
    ReadMap(map_json, out);
  } else {
    double time = 0;
    const uint64_t frame = MapFromCdr(map_json, out.map, time);
    if (frame != out.index) {
      throw FrameReadError("frame", "/map: frame " + std::to_string(frame) + " is not the /frame message's frame " +
                                        std::to_string(out.index));
    }
  }
}

}  // namespace mbl::record
