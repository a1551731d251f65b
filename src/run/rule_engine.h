#pragma once
// RuleEngine: what a table-driven goal-module does every tick, for monitors over any input type:
// the registered monitors (dependency order), then the table's own (`monitor NAME = ...` lines),
// then selection (applicability, levels, weights, the wheel of fortune; core/selector.h). The
// goal-module executes the chosen action and drives; Describe puts what was sensed and decided
// into the tick's frame, so recordings, `why` and the console explain it like any module.
//
//   RuleEngine<MyInput> engine(MyMonitors(), MyActions(), context.table);
//   const int action = engine.Decide(MyInput{...}, data.time, context.rng);  // an id in MyActions()
#include "core/monitor.h"
#include "core/rng.h"
#include "core/rule.h"
#include "core/selector.h"
#include "core/table_monitor.h"
#include "record/frame.h"

namespace mbl {

template <class Input>
class RuleEngine {
 public:
  /// `table` must have been validated against {&monitors.schema(), &actions} (the registered
  /// vocabulary of the module); `monitors` and `actions` must outlive the engine.
  RuleEngine(const MonitorRegistry<Input>& monitors, const ActionSet& actions, const RuleTable& table)
      : bank_(monitors.Instantiate()), actions_(&actions), selector_(table, table.schema(), &actions) {
    UseTable(table);
  }

  /// One tick: every monitor, then the selection. Returns the chosen rule's action id in the
  /// action set (the id of "-" when no rule competes; -1 when the set has no "-").
  /// `time`: s, the tick's (the table's `for D` monitors).
  int Decide(const Input& input, double time, Rng& rng) {
    bank_.Evaluate(input, values_);
    table_monitors_.Evaluate(time, values_);
    selector_.Select(values_, rng, decision_);
    return selector_.ChosenActionId(decision_);
  }

  /// A monitor's value this tick, by a reference resolved against Schema().
  bool Bool(const MonitorRef& ref) const { return ref.Bool(values_); }
  float Scalar(const MonitorRef& ref) const { return ref.Scalar(values_); }
  /// The registered monitors and the table's own.
  const MonitorSchema& Schema() const { return *schema_; }
  const MonitorValues& Values() const { return values_; }
  const Decision& LastDecision() const { return decision_; }
  const Selector& GetSelector() const { return selector_; }

  /// Replaces the table (validated against the same vocabulary); its own monitors start afresh.
  void SetTable(const RuleTable& table) {
    selector_ = Selector(table, table.schema(), actions_);
    UseTable(table);
  }
  /// Forgets the monitors' memory (a new run).
  void Reset() {
    bank_.Reset();
    table_monitors_.Reset();
  }

  /// The tick's monitor values, decision and chosen action into `frame`.
  void Describe(record::Frame& frame) const {
    frame.bools.assign(values_.words().begin(), values_.words().end());
    frame.bool_count = schema_->bool_count();
    frame.scalars.assign(values_.scalars().begin(), values_.scalars().end());
    frame.decision = decision_;
    frame.action = selector_.ChosenAction(decision_);
  }

 private:
  void UseTable(const RuleTable& table) {
    schema_ = table.SharedSchema();
    values_ = MonitorValues(*schema_);
    table_monitors_ = TableMonitorEvaluator(table.monitors());
    decision_ = Decision{};
  }

  MonitorBank<Input> bank_;
  const ActionSet* actions_;
  Selector selector_;
  std::shared_ptr<const MonitorSchema> schema_;
  MonitorValues values_;
  TableMonitorEvaluator table_monitors_;
  Decision decision_;
};

}  // namespace mbl
