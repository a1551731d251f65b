#pragma once
// Behaviour selection (dissertation 2.4.5), once per tick:
//   1. applicable = rules whose support holds;
//   2. weights are evaluated; a rule with weight <= 0 drops out ("zero weight");
//   3. the remaining rules on the highest level compete;
//   4. one is drawn with probability proportional to its weight (the wheel of fortune).
// No rule left: the decision says so and the action is "-" (continue).
// The Decision records every rule's status, weight and probability, the draw and the choice,
// which is what makes every recorded action explainable.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/monitor.h"
#include "core/rng.h"
#include "core/rule.h"

namespace mbl {

enum class RuleStatus : uint8_t {
  kNotApplicable,  ///< support does not hold
  kZeroWeight,     ///< applicable, but its weight is <= 0
  kApplicable,     ///< applicable, on a lower level than the competing rules
  kCompeting,      ///< on the highest level, took part in the draw
  kChosen,         ///< won the draw
};
const char* ToString(RuleStatus status);

class Decision {
 public:
  std::vector<RuleStatus> status;  ///< per rule
  std::vector<int> candidates;     ///< the competing rules' indices, in rule order
  double total_weight = 0;         ///< sum of the competing rules' weights
  double draw = -1;                ///< the uniform number in [0, 1) drawn; -1 when none competed
  int chosen = -1;                 ///< rule index, -1 when no rule competed
  int level = 0;                   ///< the competing level (meaningless when chosen == -1)
  int competing = 0;               ///< number of competing rules

  /// The rule's weight this tick; 0 when it is not applicable.
  double Weight(int rule) const { return status[rule] == RuleStatus::kNotApplicable ? 0.0 : weight_[rule]; }
  /// The rule's probability of being drawn; non-zero only for competing and chosen rules.
  double Probability(int rule) const {
    const RuleStatus s = status[rule];
    return s == RuleStatus::kCompeting || s == RuleStatus::kChosen ? weight_[rule] / total_weight : 0.0;
  }
  /// Sets an applicable rule's weight (`rule` < status.size()): for a decision read back from a
  /// recording (record::FrameFromJson); the Selector writes weights itself.
  void SetWeight(int rule, double weight) {
    if (weight_.size() < status.size()) weight_.resize(status.size());
    weight_[rule] = weight;
  }

 private:
  friend class Selector;
  // Written only for applicable rules: clearing 10,000 doubles a tick would cost more than the
  // selection itself; status says which entries are valid.
  std::vector<double> weight_;
  // Rule indices while selecting (applicable, then competing; then the applicable rules with a
  // weight function); sized once, never cleared, so a tick does not pay for zeroing 10,000 entries.
  std::vector<int> scratch_;
};

class Selector {
 public:
  /// Compiles a table against the schema it was validated with; with the action set too, the
  /// rules' action ids (ActionId) are that set's.
  Selector(const RuleTable& table, const MonitorSchema& schema, const ActionSet* actions = nullptr);

  /// Makes a decision for this tick; reuses `out`'s storage (no allocation after the first call).
  void Select(const MonitorValues& values, Rng& rng, Decision& out) const;
  /// Steps 1-3 only, without a draw (what `mbl select` prints before drawing).
  void Evaluate(const MonitorValues& values, Decision& out) const;
  /// Step 4 on an evaluated decision.
  void Draw(Rng& rng, Decision& out) const;

  int size() const { return static_cast<int>(levels_.size()); }
  const std::string& action(int rule) const { return actions_[rule]; }
  int level(int rule) const { return levels_[rule]; }
  /// The chosen rule's action, "-" when none.
  const std::string& ChosenAction(const Decision& d) const;
  /// The rule's action id in the action set (-1 without one).
  int ActionId(int rule) const { return action_ids_[rule]; }
  /// The chosen rule's action id; when none, the id of "-" (continue).
  int ChosenActionId(const Decision& d) const { return d.chosen >= 0 ? action_ids_[d.chosen] : continue_id_; }

 private:
  // A weight function: its scalar monitor's slot and its points in points_. Constant weights
  // sit in constant_ and skip interpolation (two thirds of a typical table's rules).
  struct WeightFn {
    int scalar_slot;
    uint32_t first_point;
    uint32_t point_count;
  };

  // Applicability by veto: for each boolean monitor slot and value, the rules whose support
  // that value contradicts. A tick then costs one store per contradicted term instead of a test
  // of every term of every rule. Index 2 * slot + value into veto_begin_ (CSR into veto_rules_).
  std::vector<uint32_t> veto_begin_;
  std::vector<int> veto_rules_;
  std::vector<int> levels_;
  std::vector<WeightFn> weights_;     // per rule (point_count 0: constant weight)
  std::vector<double> constant_;      // per rule: the constant weight (0 for a weight function)
  std::vector<uint8_t> is_function_;  // per rule: 1 when the weight is a function
  std::vector<WeightPoint> points_;
  std::vector<std::string> actions_;
  std::vector<int> action_ids_;
  std::string continue_ = "-";
  int continue_id_ = -1;
};

/// The decision as JSON: {draw, chosen, action, level, competing, rules: [{index, action, level,
/// status, weight, probability}]}.
nlohmann::json DecisionToJson(const Decision& decision, const Selector& selector);

}  // namespace mbl
