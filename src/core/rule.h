#pragma once
// Behaviour rules and rule tables (.mbt files).
//
// A rule line:   ACTION LEVEL WEIGHT [SUPPORT...] [; comment]
//   LEVEL   integer; only the applicable rules on the highest level compete.
//   WEIGHT  a number 0..1e6 (kMaxWeight), or a weight function =SCALAR:w@v,w@v,... (weight w where the scalar
//           monitor equals v, linear between points, constant beyond the ends, v strictly
//           increasing).
//   SUPPORT boolean monitors required true (NAME) or false (!NAME).
// A monitor line:  monitor NAME = EXPRESSION [for DURATION] [; description]   (table_monitor.h)
// Lines starting with '#' and blank lines are kept as they are. Load -> Save is byte-exact;
// a rule that is edited is written back in canonical form.
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/action.h"
#include "core/error.h"
#include "core/monitor.h"
#include "core/table_monitor.h"

namespace mbl {

/// What a table is validated against.
struct Vocabulary {
  const MonitorSchema* monitors = nullptr;
  const ActionSet* actions = nullptr;
};

/// The largest weight a rule may have: a table's total weight then stays far from overflow
/// (a million rules at the bound sum to 1e12), so every competing rule's probability is exact.
inline constexpr double kMaxWeight = 1e6;

struct WeightPoint {
  double weight = 0;  ///< w, 0..kMaxWeight
  double value = 0;   ///< v, the scalar monitor's value
  friend bool operator==(const WeightPoint&, const WeightPoint&) = default;
};

struct Weight {
  double constant = 1.0;            ///< the weight when `scalar` is empty
  std::string scalar;               ///< the weight function's scalar monitor; "" for a constant
  std::vector<WeightPoint> points;  ///< values strictly increasing
  bool is_function() const { return !scalar.empty(); }
  /// The weight when the scalar monitor reads x (piecewise linear, clamped at the ends).
  /// A NaN reading means "unknown" and gives weight 0.
  double At(double x) const;
  friend bool operator==(const Weight&, const Weight&) = default;
};

struct SupportTerm {
  std::string monitor;
  bool required = true;  ///< true: NAME must hold; false: !NAME
  friend bool operator==(const SupportTerm&, const SupportTerm&) = default;
};

struct Rule {
  std::string action;
  int level = 0;
  Weight weight;
  std::vector<SupportTerm> support;
  std::string comment;  ///< text after ';', leading blanks trimmed
  friend bool operator==(const Rule&, const Rule&) = default;
};

/// The piecewise-linear weight function through `points` (values strictly increasing) at x:
/// linear between points, constant beyond the ends; NaN (an unknown reading) or no points give 0.
inline double PiecewiseLinear(std::span<const WeightPoint> p, double x) {
  // Branch-free: the selector evaluates thousands of these per tick with unpredictable inputs.
  const size_t n = p.size();
  if (n < 2) return n == 1 && x == x ? p[0].weight : 0.0;
  size_t i = 1;  // right end of x's segment, clamped to the first and last segment
  for (size_t k = 1; k + 1 < n; ++k) i += p[k].value < x;
  const double lo = p[0].value, hi = p[n - 1].value;
  const double xc = x < lo ? lo : (x > hi ? hi : x);  // minsd/maxsd; a NaN stays NaN
  const double t = (xc - p[i - 1].value) / (p[i].value - p[i - 1].value);
  const double w = p[i - 1].weight * (1.0 - t) + p[i].weight * t;  // exact at t = 0 and t = 1
  return x == x ? w : 0.0;
}

/// Formats a rule in the canonical table syntax.
std::string FormatRule(const Rule& rule);
std::string FormatWeight(const Weight& weight);
/// Shortest text that reads back as the same double ("10", "0.25", "1e-07").
std::string FormatNumber(double value);

/// All the errors found in one table; what() lists them, one per line.
class TableError : public InputError {
 public:
  explicit TableError(std::vector<Diagnostic> diagnostics);
  const char* what() const noexcept override { return text_.c_str(); }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
  std::string text_;
};

class RuleTable {
 public:
  /// Parses a whole table; throws TableError listing every error.
  static RuleTable Parse(std::string_view text, const std::string& filename, const Vocabulary& vocab);
  static RuleTable Load(const std::string& path, const Vocabulary& vocab);

  /// Parses the console's rule command `~ACTION LEVEL WEIGHT; comment` (the '~' is optional)
  /// into a rule with the given support. Throws TableError.
  static Rule ParseCommand(std::string_view command, std::vector<SupportTerm> support, const Vocabulary& vocab);

  /// The table text: the loaded text exactly, with edited rules in canonical form.
  std::string Save() const;
  /// Writes Save() to a file atomically (a temporary file renamed over the target).
  void SaveTo(const std::string& path) const;

  int size() const { return static_cast<int>(rule_lines_.size()); }
  const Rule& rule(int index) const { return *lines_[rule_lines_[index]].rule; }
  /// Line number (1-based) of a rule in the saved text.
  int line_of(int index) const { return rule_lines_[index] + 1; }
  const std::string& filename() const { return filename_; }

  // Live edits. Each validates against the vocabulary the table was loaded with and throws
  // TableError (location "<edit>") without changing the table when invalid.
  /// Appends a rule at the end; returns its index.
  int Add(const Rule& rule);
  void Remove(int index);
  void SetLevelAndWeight(int index, int level, const Weight& weight);
  /// Moves a rule one line up (delta -1) or down (+1), past a comment or another rule.
  /// Returns the rule's new index; a rule already at the edge stays.
  int Move(int index, int delta);

  /// What the rules were validated against: the vocabulary's monitors followed by the table's
  /// own (`monitor` lines), and its actions. Selectors and monitor values are made from this.
  const Vocabulary& vocabulary() const { return vocab_; }
  const MonitorSchema& schema() const { return *vocab_.monitors; }
  /// schema(), kept alive by the pointer (a table's own monitors make a schema of its own; the
  /// vocabulary's is not owned).
  std::shared_ptr<const MonitorSchema> SharedSchema() const {
    return schema_ ? schema_ : std::shared_ptr<const MonitorSchema>(std::shared_ptr<void>(), vocab_.monitors);
  }
  /// The monitors the table defines (evaluate them with a TableMonitorEvaluator).
  const TableMonitorSet& monitors() const { return monitors_; }

 private:
  struct Line {
    std::string text;          ///< as loaded, or canonical after an edit
    std::optional<Rule> rule;  ///< set for rule lines
  };
  void Reindex();
  void Validate(const Rule& rule) const;

  std::vector<Line> lines_;
  std::vector<int> rule_lines_;
  bool final_newline_ = true;
  std::string filename_;
  Vocabulary vocab_;
  TableMonitorSet monitors_;
  std::shared_ptr<const MonitorSchema> schema_;  // the combined schema when the table defines monitors
};

}  // namespace mbl
