#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/rule.h"
#include "core/selector.h"
#include "core/table_monitor.h"
#include "test_vocabulary.h"

namespace mbl {
namespace {

using testing::TestVocabulary;

RuleTable Parse(std::string_view text) { return RuleTable::Parse(text, "t.mbt", TestVocabulary()); }

// Every error of parsing `text`, "line:column: message" one per line.
std::string ErrorsOf(std::string_view text) {
  try {
    Parse(text);
  } catch (const TableError& e) {
    std::string out;
    for (const Diagnostic& d : e.diagnostics()) {
      out += std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": " + d.message + "\n";
    }
    return out;
  }
  return "no error";
}

// The test vocabulary's slots: booleans A..F are 0..5, scalars X, Y are 0, 1.
struct Situation {
  explicit Situation(const RuleTable& t) : table(t), values(t.schema()), eval(t.monitors()) {}
  Situation& Set(std::string_view name, double v) {
    const int id = *table.schema().Find(name);
    if (table.schema().info(id).kind == MonitorKind::kBool) {
      values.SetBool(table.schema().slot(id), v != 0);
    } else {
      values.SetScalar(table.schema().slot(id), static_cast<float>(v));
    }
    return *this;
  }
  double Get(std::string_view name) const {
    const int id = *table.schema().Find(name);
    return table.schema().info(id).kind == MonitorKind::kBool ? values.Bool(table.schema().slot(id))
                                                              : values.Scalar(table.schema().slot(id));
  }
  Situation& Tick(double t) {
    eval.Evaluate(t, values);
    return *this;
  }
  const RuleTable& table;
  MonitorValues values;
  TableMonitorEvaluator eval;
};

TEST(TableMonitor, ComparisonsBooleansAndArithmetic) {
  const RuleTable t = Parse(
      "monitor NEAR = X < 200 ; something close ahead\n"
      "monitor BLOCKED = NEAR & !A\n"
      "monitor GAP = abs(X - Y) / 2\n"
      "monitor WIDE = min(X, Y) >= 100 | B\n"
      "GO 10 1 BLOCKED\n");
  ASSERT_EQ(t.monitors().size(), 4);
  EXPECT_EQ(t.schema().size(), TestVocabulary().monitors->size() + 4);
  Situation s(t);
  s.Set("X", 150).Set("Y", 350).Tick(0);
  EXPECT_EQ(s.Get("NEAR"), 1);
  EXPECT_EQ(s.Get("BLOCKED"), 1);
  EXPECT_DOUBLE_EQ(s.Get("GAP"), 100);
  EXPECT_EQ(s.Get("WIDE"), 1);
  s.Set("A", 1).Set("X", 50).Tick(0.1);
  EXPECT_EQ(s.Get("BLOCKED"), 0);
  EXPECT_EQ(s.Get("WIDE"), 0);
  s.Set("B", 1).Tick(0.2);
  EXPECT_EQ(s.Get("WIDE"), 1);
  // The rule's support names a table monitor; the selector reads its slot.
  const Selector selector(t, t.schema());
  Decision d;
  s.Set("A", 0).Tick(0.3);
  selector.Evaluate(s.values, d);
  EXPECT_EQ(d.status[0], RuleStatus::kCompeting);
}

TEST(TableMonitor, KindsDescriptionsAndDefinitionsGoIntoTheSchema) {
  const RuleTable t = Parse("monitor NEAR = X < 200 ; close ahead\nmonitor GAP = X - Y\nmonitor SLOW = A for 2s\n");
  const MonitorInfo& near = t.schema().info(*t.schema().Find("NEAR"));
  EXPECT_EQ(near.kind, MonitorKind::kBool);
  EXPECT_EQ(near.description, "close ahead");
  EXPECT_EQ(near.definition, "X < 200");
  EXPECT_EQ(near.reads, std::vector<std::string>{"X"});
  const MonitorInfo& gap = t.schema().info(*t.schema().Find("GAP"));
  EXPECT_EQ(gap.kind, MonitorKind::kScalar);
  EXPECT_EQ(gap.description, "X - Y");  // no comment: the definition describes it
  EXPECT_EQ(t.schema().info(*t.schema().Find("SLOW")).definition, "A for 2s");
  // The built-in monitors keep their slots.
  for (int id = 0; id < TestVocabulary().monitors->size(); ++id) {
    EXPECT_EQ(t.schema().slot(id), TestVocabulary().monitors->slot(id));
  }
}

TEST(TableMonitor, DefinitionsInAnyOrderAreEvaluatedInDependencyOrder) {
  const RuleTable t = Parse("monitor TOP = MID & C\nmonitor MID = LOW | B\nmonitor LOW = X > 1\n");
  Situation s(t);
  s.Set("X", 5).Set("C", 1).Tick(0);
  EXPECT_EQ(s.Get("LOW"), 1);
  EXPECT_EQ(s.Get("MID"), 1);
  EXPECT_EQ(s.Get("TOP"), 1);  // on the same tick, not one late
}

TEST(TableMonitor, HeldForADuration) {
  const RuleTable t = Parse("monitor SLOW = X < 0.05 for 2s\nmonitor BRIEF = A for 250ms\n");
  Situation s(t);
  double time = 0;
  auto run = [&](double x, double until) {
    for (; time < until - 1e-12; time += 0.1) s.Set("X", x).Tick(time);
  };
  run(0.01, 1.95);  // 0.0 .. 1.9: held 1.9 s
  EXPECT_EQ(s.Get("SLOW"), 0);
  run(0.01, 2.05);  // t = 2.0: held 2 s (sums of 0.1 are not exact; a hair of tolerance)
  EXPECT_EQ(s.Get("SLOW"), 1);
  run(1.0, 2.15);  // one tick false: starts again
  EXPECT_EQ(s.Get("SLOW"), 0);
  run(0.01, 4.05);
  EXPECT_EQ(s.Get("SLOW"), 0);  // 2.2 .. 4.0 is 1.8 s
  run(0.01, 4.25);
  EXPECT_EQ(s.Get("SLOW"), 1);
  s.eval.Reset();
  s.Tick(time);
  EXPECT_EQ(s.Get("SLOW"), 0);  // a new run forgets
}

TEST(TableMonitor, UnknownValuesMakeComparisonsFalse) {
  const RuleTable t =
      Parse("monitor LT = X < 1\nmonitor NE = X != 1\nmonitor NOT_LT = !(X < 1)\nmonitor M = min(X, 3)\n");
  Situation s(t);
  s.Set("X", std::numeric_limits<double>::quiet_NaN()).Tick(0);
  EXPECT_EQ(s.Get("LT"), 0);
  EXPECT_EQ(s.Get("NE"), 0);  // IEEE would say true; an unknown reading is not "different"
  EXPECT_EQ(s.Get("NOT_LT"), 1);
  EXPECT_TRUE(std::isnan(s.Get("M")));
}

TEST(TableMonitor, PrecedenceIsTheUsualOne) {
  const RuleTable t = Parse(
      "monitor P = 1 + 2 * 3 - -4 / 2\nmonitor Q = A | B & C\nmonitor R = !A & B\nmonitor S = (1 + 2) * 3 == 9\n");
  Situation s(t);
  s.Set("A", 1).Set("B", 0).Set("C", 0).Tick(0);
  EXPECT_DOUBLE_EQ(s.Get("P"), 9);
  EXPECT_EQ(s.Get("Q"), 1);  // A | (B & C)
  EXPECT_EQ(s.Get("R"), 0);  // (!A) & B
  EXPECT_EQ(s.Get("S"), 1);
}

TEST(TableMonitor, RoundTripsByteForByte) {
  const std::string text =
      "# my monitors\n"
      "monitor   NEAR=X<200   ;  near\n"
      "\tmonitor FAR = X > 900 for 1500ms\n"
      "GO 10 =GAP:1@0,2@10 NEAR\n"
      "monitor GAP = abs( X-Y )\n";
  EXPECT_EQ(Parse(text).Save(), text);
  EXPECT_EQ(Parse(text).monitors().monitor(0).expression, "X<200");
}

TEST(TableMonitor, ErrorsNameLineColumnAndWhatWasExpected) {
  EXPECT_EQ(ErrorsOf("monitor NEAR = Z < 3\n"), "1:16: unknown monitor 'Z' (see `mbl monitors`)\n");
  EXPECT_EQ(ErrorsOf("monitor NEAR = X & A\n"), "1:16: '&' needs a boolean on each side; 'X' is a scalar monitor\n");
  EXPECT_EQ(ErrorsOf("monitor N = A < 3\n"), "1:13: '<' needs a scalar on each side; 'A' is a boolean monitor\n");
  EXPECT_EQ(ErrorsOf("monitor N = !(X + 1)\n"), "1:14: '!' needs a boolean; it is a scalar\n");
  EXPECT_EQ(ErrorsOf("monitor N = X for 2s\n"), "1:9: 'for 2s' needs a boolean expression; 'X' is a scalar\n");
  EXPECT_EQ(ErrorsOf("monitor N = A for 2\n"), "1:19: expected a duration with its unit, e.g. 2s or 500ms\n");
  EXPECT_EQ(ErrorsOf("monitor N = A for 0s\n"), "1:19: expected a duration above 0 and at most 3600 s\n");
  EXPECT_EQ(ErrorsOf("monitor N = X = 3\n"), "1:15: expected '==' to compare (a single '=' only follows the name)\n");
  EXPECT_EQ(ErrorsOf("monitor N = 1 < X < 3\n"), "1:19: comparisons do not chain; combine them with '&'\n");
  EXPECT_EQ(ErrorsOf("monitor N = (X < 3\n"), "1:19: expected ')' to close the '(' at column 13\n");
  EXPECT_EQ(ErrorsOf("monitor N = sqrt(X)\n"), "1:13: unknown function 'sqrt' (abs, min, max)\n");
  EXPECT_EQ(ErrorsOf("monitor N = min(X)\n"), "1:18: expected ',' and a second argument of min\n");
  EXPECT_EQ(ErrorsOf("monitor N = X < \n"), "1:17: expected a number, a monitor name or '(' here\n");
  EXPECT_EQ(ErrorsOf("monitor N = X < 3 B\n"), "1:19: unexpected 'B' after the expression\n");
  EXPECT_EQ(ErrorsOf("monitor near = A\n"),
            "1:9: expected monitor NAME = EXPRESSION, the name in capitals (A-Z, 0-9, _)\n");
  EXPECT_EQ(ErrorsOf("monitor N A\n"), "1:11: expected '=' after the monitor's name\n");
  EXPECT_EQ(ErrorsOf("monitor A = B\n"), "1:9: 'A' is already a built-in monitor (see `mbl monitors`)\n");
  EXPECT_EQ(ErrorsOf("monitor N = A\nmonitor N = B\n"), "2:9: monitor 'N' is already defined on line 1\n");
  EXPECT_EQ(ErrorsOf("monitor N = 1e999 < X\n"), "1:13: expected a finite number, got '1e999'\n");
  // A rule naming a table monitor of the wrong kind, or one that does not exist.
  EXPECT_EQ(ErrorsOf("monitor GAP = X - Y\nGO 1 1 GAP\n"),
            "2:8: 'GAP' is a scalar monitor; a support needs boolean monitors\n");
}

TEST(TableMonitor, CyclesAreReportedOnceWithoutACascade) {
  EXPECT_EQ(ErrorsOf("monitor P = Q & A\nmonitor Q = R | B\nmonitor R = P\nmonitor S = P & C\nGO 1 1 S\n"),
            "3:9: monitor dependency cycle: P -> Q -> R -> P\n");
  EXPECT_EQ(ErrorsOf("monitor SELF = !SELF\n"), "1:9: monitor dependency cycle: SELF -> SELF\n");
}

TEST(TableMonitor, EveryErrorOfATableIsReportedInLineOrder) {
  EXPECT_EQ(ErrorsOf("GO 1 1 NOPE\nmonitor N = Z\nLEFT x 1\n"),
            "1:8: unknown monitor 'NOPE' (see `mbl monitors`)\n"
            "2:13: unknown monitor 'Z' (see `mbl monitors`)\n"
            "3:6: expected an integer level, got 'x'\n");
}

TEST(TableMonitor, HostileExpressionsAreBounded) {
  std::string deep = "monitor N = " + std::string(200, '(') + "A" + std::string(200, ')') + "\n";
  EXPECT_NE(ErrorsOf(deep).find("nested too deeply"), std::string::npos);
  std::string nots = "monitor N = " + std::string(900, '!') + "A\n";
  EXPECT_NE(ErrorsOf(nots).find("nested too deeply"), std::string::npos);
  std::string longer = "monitor N = X" + std::string(1200, ' ') + "< 1\n";
  EXPECT_NE(ErrorsOf(longer).find("longer than 1000 characters"), std::string::npos);
  // Long but flat: fine, and evaluated with a stack no deeper than needed.
  std::string sum = "monitor N = X";
  for (int i = 0; i < 200; ++i) sum += "+1";
  const RuleTable t = Parse(sum + "\n");
  Situation s(t);
  s.Set("X", 1).Tick(0);
  EXPECT_DOUBLE_EQ(s.Get("N"), 201);
  EXPECT_EQ(t.monitors().monitor(0).stack, 2);
}

}  // namespace
}  // namespace mbl
