#pragma once
// Monitors defined in a table, without C++ (dissertation 2.2, F3b: monitors that use other
// monitors). A `.mbt` line
//
//   monitor NAME = EXPRESSION [for DURATION] [; description]
//
// defines a monitor over the values of other monitors of the same tick:
//
//   monitor NEAR_WALL = PSD_FRONT < 200                 ; a wall within 20 cm ahead
//   monitor BLOCKED   = NEAR_WALL & !GOAL_AHEAD
//   monitor SQUEEZED  = min(PSD_LEFT, PSD_RIGHT) < 120
//   monitor SLOW      = abs(SPEED) < 0.05 for 2s       ; held for two seconds
//   monitor GAP       = PSD_LEFT - PSD_RIGHT            ; a scalar monitor
//
// Operators, loosest first: `|`; `&`; `!`; comparisons `< <= > >= == !=`; `+ -`; `* /`; unary
// `-`; then numbers, monitor names, `( )`, `abs(x)`, `min(a, b)`, `max(a, b)`. `& | !` take
// booleans, everything else scalars; a comparison is boolean, arithmetic is scalar, and the
// expression's type is the monitor's kind. A comparison with an unknown scalar (NaN) is false.
// `for D` (D in `s` or `ms`, 0 < D <= 3600 s) makes a boolean monitor true only once its
// expression has been true on every tick for D.
//
// Definitions may come in any order and use each other; they are evaluated after the built-in
// monitors, in dependency order. Names, cycles and types are checked when the table loads.
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/monitor.h"

namespace mbl {

/// The most monitors one table may define, and the longest expression (characters): bounds that
/// keep a hostile table's cost per tick and its parse small.
inline constexpr int kMaxTableMonitors = 1000;
inline constexpr size_t kMaxMonitorExpression = 1000;

/// One step of a compiled expression, run on a small stack of doubles.
struct MonitorOp {
  enum class Code : uint8_t {
    kNumber,
    kBool,
    kScalar,  // push value / the boolean at slot / the scalar at slot
    kNeg,
    kNot,
    kAbs,
    kAdd,
    kSub,
    kMul,
    kDiv,
    kMin,
    kMax,
    kLt,
    kLe,
    kGt,
    kGe,
    kEq,
    kNe,
    kAnd,
    kOr,
  };
  Code code = Code::kNumber;
  int slot = 0;
  double value = 0;
};

/// A table-defined monitor, parsed, checked and compiled.
struct TableMonitor {
  std::string name;
  std::string expression;  ///< as written, without `for ...`
  double hold = 0;         ///< s; > 0: true only once the expression has held this long
  std::string hold_text;   ///< as written, e.g. "2s" ("" without `for`)
  std::string comment;     ///< text after ';'
  MonitorKind kind = MonitorKind::kBool;
  std::vector<std::string> reads;  ///< monitors the expression names, in order of appearance
  SourceLocation where;            ///< of the name
  std::vector<MonitorOp> program;  ///< filled by Resolve
  int stack = 0;                   ///< deepest stack the program needs
  int slot = 0;                    ///< where its value goes
  /// The definition as `mbl monitors` shows it: "EXPRESSION [for D]".
  std::string Definition() const { return hold_text.empty() ? expression : expression + " for " + hold_text; }
};

/// The monitor definitions of one table.
class TableMonitorSet {
 public:
  /// Whether a table line is a monitor definition (its first word is `monitor`).
  static bool IsDefinition(std::string_view line);
  /// Parses a definition line (syntax only; names are resolved by Resolve). Problems go to `errors`.
  void ParseLine(std::string_view line, const std::string& file, int line_number, std::vector<Diagnostic>& errors);
  /// Resolves names against `base` and each other, checks types and cycles, and compiles. Returns
  /// `base`'s monitors followed by these, in definition order (so base's slots are unchanged).
  std::shared_ptr<const MonitorSchema> Resolve(const MonitorSchema& base, std::vector<Diagnostic>& errors);

  bool empty() const { return monitors_.empty(); }
  int size() const { return static_cast<int>(monitors_.size()); }
  const TableMonitor& monitor(int i) const { return monitors_[i]; }
  /// Indices into monitor(), in an order where each comes after the table monitors it reads.
  const std::vector<int>& order() const { return order_; }

  /// A node of a parsed expression (until Resolve compiles it).
  struct Node {
    enum class Kind : uint8_t { kNumber, kName, kUnary, kBinary } kind = Kind::kNumber;
    MonitorOp::Code op = MonitorOp::Code::kNumber;
    double value = 0;
    std::string name;    // kName; the operator's text otherwise
    int column = 0;      // of the operator, number or name
    int a = -1, b = -1;  // operands (node indices)
    int start = 0;       // of the sub-expression's first character (for messages)
  };

 private:
  std::vector<TableMonitor> monitors_;
  std::vector<Node> nodes_;
  std::vector<int> roots_;  // per monitor
  std::vector<int> order_;
};

/// Evaluates a table's monitors once per tick, after the built-in ones, without allocating.
class TableMonitorEvaluator {
 public:
  TableMonitorEvaluator() = default;
  /// `set` must have been resolved; it must outlive the evaluator.
  explicit TableMonitorEvaluator(const TableMonitorSet& set);
  /// Reads the built-in (and earlier table) monitors' values in `values` and writes these.
  /// `time`: s, the tick's time (for `for D`).
  void Evaluate(double time, MonitorValues& values);
  /// Forgets what has held (a new run).
  void Reset();
  bool empty() const { return entries_.empty(); }

 private:
  struct Entry {
    uint32_t first_op, op_count;
    int slot;
    MonitorKind kind;
    double hold;
    double since;  // s, when the expression last became true; NaN while false
  };
  std::vector<Entry> entries_;
  std::vector<MonitorOp> ops_;
  std::vector<double> stack_;
};

}  // namespace mbl
