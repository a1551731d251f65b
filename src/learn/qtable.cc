#include "learn/qtable.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>

#include "core/error.h"
#include "core/file.h"
#include "robot/text_scan.h"

namespace mbl::learn {

QTable::QTable(const ProblemDef& def)
    : def_(def),
      states_(def.states.rings * def.states.sectors),
      actions_(def.actions.speeds * def.actions.turns),
      q_(static_cast<size_t>(states_) * actions_, def.q_init) {}

double QTable::Value(int s) const {
  if (s >= states_) return 0;
  return Q(s, Best(s));
}

int QTable::Best(int s) const {
  const double* row = &q_[static_cast<size_t>(s) * actions_];
  int best = 0;
  for (int a = 1; a < actions_; ++a) {
    if (row[a] > row[best]) best = a;
  }
  return best;
}

namespace {

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// A header line "KEYWORD k1 v1 k2 v2 ...": the values of the given keys, in that order.
std::vector<double> Keys(const std::string& file, const TextLine& line, const std::vector<Token>& t,
                         const std::vector<std::string_view>& keys) {
  std::vector<double> values;
  for (size_t i = 0; i < keys.size(); ++i) {
    const size_t k = 1 + 2 * i;
    if (k >= t.size()) {
      const int column = static_cast<int>(line.text.size()) + 1;
      throw InputError({file, line.number, column},
                       "expected '" + std::string(keys[i]) + " VALUE' after '" + std::string(t[0].text) + "'");
    }
    if (t[k].text != keys[i]) {
      throw InputError({file, line.number, t[k].column},
                       "expected '" + std::string(keys[i]) + "', got '" + std::string(t[k].text) + "'");
    }
    if (k + 1 >= t.size()) {
      throw InputError({file, line.number, t[k].column}, "expected a number after '" + std::string(keys[i]) + "'");
    }
    values.push_back(ParseNumber(file, line.number, t[k + 1], keys[i]));
  }
  if (t.size() > 1 + 2 * keys.size()) {
    const Token& extra = t[1 + 2 * keys.size()];
    throw InputError({file, line.number, extra.column},
                     "unexpected '" + std::string(extra.text) + "' at the end of the line");
  }
  return values;
}

int Whole(const std::string& file, const TextLine& line, const Token& token, double x, int lo, int hi,
          std::string_view what) {
  if (x != std::floor(x) || x < lo || x > hi) {
    throw InputError({file, line.number, token.column}, "expected " + std::string(what) + " (an integer " +
                                                            std::to_string(lo) + ".." + std::to_string(hi) +
                                                            "), got '" + std::string(token.text) + "'");
  }
  return static_cast<int>(x);
}

}  // namespace

std::string FormatQTable(const QTable& table) {
  const ProblemDef& d = table.Def();
  std::string out = "mbl-qtable 1\n";
  out += "# Q-values of the trajectory learner: minus the expected time (s) to reach the goal.\n";
  out += "states rings " + std::to_string(d.states.rings) + " sectors " + std::to_string(d.states.sectors) + " reach " +
         Num(d.states.reach) + " horizon " + Num(d.states.horizon) + " span_deg " + Num(RadToDeg(d.states.span)) +
         " growth " + Num(d.states.growth) + "\n";
  out += "actions speeds " + std::to_string(d.actions.speeds) + " turns " + std::to_string(d.actions.turns) +
         " max_speed " + Num(d.actions.max_speed) + " max_turn_deg " + Num(RadToDeg(d.actions.max_turn)) +
         " duration " + Num(d.actions.duration) + " reverse " + (d.actions.reverse ? "1" : "0") + "\n";
  out += "problem leave_penalty " + Num(d.leave_penalty) + " init " + Num(d.q_init) + "\n";
  out += "trained steps " + std::to_string(table.trained_steps) + " sim_hours " + Num(table.sim_hours) + " seed " +
         std::to_string(table.seed) + "\n";
  for (int s = 0; s < table.States(); ++s) {
    out += "q " + std::to_string(s);
    for (int a = 0; a < table.Actions(); ++a) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " %.7g", table.Q(s, a));
      out += buf;
    }
    out += "\n";
  }
  out += "end\n";
  return out;
}

QTable ParseQTable(std::string_view text, const std::string& file) {
  const std::vector<TextLine> lines = SplitLines(text);
  enum Stage { kMagic, kStates, kActions, kProblem, kRows, kDone };
  Stage stage = kMagic;
  ProblemDef def;
  std::optional<QTable> table;
  int next_row = 0;
  int last_line = 0;
  const auto expect = [&](const TextLine& line, const Token& t, const std::string& what) {
    throw InputError({file, line.number, t.column}, "expected " + what + ", got '" + std::string(t.text) + "'");
  };
  for (const TextLine& line : lines) {
    last_line = line.number;
    const std::vector<Token> t = SplitTokens(line.text, "#");
    if (t.empty()) continue;
    const std::string_view key = t[0].text;
    switch (stage) {
      case kMagic:
        if (key != "mbl-qtable") expect(line, t[0], "'mbl-qtable 1' (not a Q-table file?)");
        if (t.size() != 2) throw InputError({file, line.number, t[0].column}, "expected 'mbl-qtable VERSION'");
        if (t[1].text != "1")
          throw InputError({file, line.number, t[1].column},
                           "unsupported Q-table version '" + std::string(t[1].text) + "' (this build reads version 1)");
        stage = kStates;
        break;
      case kStates: {
        if (key != "states") expect(line, t[0], "'states rings N sectors N reach M horizon M span_deg D growth G'");
        const auto v = Keys(file, line, t, {"rings", "sectors", "reach", "horizon", "span_deg", "growth"});
        def.states.rings = Whole(file, line, t[2], v[0], 1, 200, "rings");
        def.states.sectors = Whole(file, line, t[4], v[1], 1, 360, "sectors");
        def.states.reach = v[2];
        def.states.horizon = v[3];
        def.states.span = DegToRad(v[4]);
        def.states.growth = v[5];
        stage = kActions;
        break;
      }
      case kActions: {
        if (key != "actions")
          expect(line, t[0], "'actions speeds N turns N max_speed V max_turn_deg W duration T reverse 0|1'");
        const auto v = Keys(file, line, t, {"speeds", "turns", "max_speed", "max_turn_deg", "duration", "reverse"});
        def.actions.speeds = Whole(file, line, t[2], v[0], 1, 101, "speeds");
        def.actions.turns = Whole(file, line, t[4], v[1], 1, 101, "turns");
        def.actions.max_speed = v[2];
        def.actions.max_turn = DegToRad(v[3]);
        def.actions.duration = v[4];
        def.actions.reverse = Whole(file, line, t[12], v[5], 0, 1, "reverse") == 1;
        stage = kProblem;
        break;
      }
      case kProblem: {
        if (key != "problem") expect(line, t[0], "'problem leave_penalty S init Q'");
        const auto v = Keys(file, line, t, {"leave_penalty", "init"});
        def.leave_penalty = v[0];
        def.q_init = v[1];
        try {
          ValidateProblem(def, file);
        } catch (const InputError& e) {
          throw InputError({file, line.number, 1}, e.message());
        }
        table.emplace(def);
        stage = kRows;
        break;
      }
      case kRows:
        if (key == "trained") {
          if (next_row != 0)
            expect(line, t[0], "'q " + std::to_string(next_row) + " ...' ('trained' goes before the rows)");
          const auto v = Keys(file, line, t, {"steps", "sim_hours", "seed"});
          if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[0] > 9e18 || v[2] > 1.8e19) {
            throw InputError({file, line.number, 1}, "expected non-negative steps, sim_hours and seed");
          }
          table->trained_steps = static_cast<int64_t>(v[0]);
          table->sim_hours = v[1];
          table->seed = static_cast<uint64_t>(v[2]);
        } else if (key == "q") {
          if (next_row >= table->States())
            expect(line, t[0], "'end' after " + std::to_string(table->States()) + " rows");
          if (t.size() < 2) throw InputError({file, line.number, t[0].column}, "expected a state index after 'q'");
          const int s = ParseInt(file, line.number, t[1], "a state index");
          if (s != next_row)
            throw InputError({file, line.number, t[1].column}, "expected state " + std::to_string(next_row) +
                                                                   " (rows in order), got " + std::to_string(s));
          const int want = table->Actions();
          if (static_cast<int>(t.size()) - 2 != want) {
            const int column = static_cast<int>(t.size()) - 2 > want ? t[static_cast<size_t>(want) + 2].column
                                                                     : static_cast<int>(line.text.size()) + 1;
            throw InputError(
                {file, line.number, column},
                "expected " + std::to_string(want) + " Q-values (one per action), got " + std::to_string(t.size() - 2));
          }
          for (int a = 0; a < want; ++a)
            table->Q(s, a) = ParseNumber(file, line.number, t[static_cast<size_t>(a) + 2], "a Q-value");
          ++next_row;
        } else if (key == "end") {
          if (next_row != table->States())
            expect(line, t[0],
                   "'q " + std::to_string(next_row) + " ...' (" + std::to_string(table->States()) +
                       " rows, one per state)");
          if (t.size() != 1)
            throw InputError({file, line.number, t[1].column},
                             "unexpected '" + std::string(t[1].text) + "' after 'end'");
          stage = kDone;
        } else {
          expect(line, t[0], "'q STATE VALUES...', 'trained ...' or 'end'");
        }
        break;
      case kDone: expect(line, t[0], "nothing after 'end'");
    }
  }
  if (stage != kDone) {
    static const char* what[] = {"'mbl-qtable 1'", "'states ...'", "'actions ...'", "'problem ...'",
                                 "more 'q' rows and 'end'"};
    throw InputError({file, last_line + 1, 1}, std::string("unexpected end of file: expected ") + what[stage]);
  }
  return std::move(*table);
}

QTable LoadQTable(const std::string& path) { return ParseQTable(ReadTextFile(path, {path, 0, 0}), path); }

void SaveQTable(const QTable& table, const std::string& path) {
  WriteFileAtomically(path, FormatQTable(table), "the Q-table");
}

}  // namespace mbl::learn
