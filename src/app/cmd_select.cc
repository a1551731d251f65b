// `mbl select FILE.mbt --set 'NAME,!NAME,SCALAR=3.5'`: one hand-set situation through the
// selector, with every rule's status, weight and probability and, over N draws, how often each
// rule won. Users unit-test their tables with it.
#include <charconv>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/commands.h"
#include "app/vocabulary.h"
#include "core/selector.h"

namespace mbl::app {
namespace {

struct SelectOptions {
  std::string file;
  std::string set;
  int64_t draws = 1;
  uint64_t seed = 1;
  bool json = false;
  std::shared_ptr<std::string> vocabulary;
};

// Parses "NAME,!NAME,SCALAR=3.5" into values of the table's schema; monitors not named stay
// false / 0. The table's own monitors are not set: they follow from the ones they read.
MonitorValues ParseSituation(const std::string& spec, const RuleTable& table) {
  const MonitorSchema& schema = table.schema();
  MonitorValues values(schema);
  const std::string where = "--set";
  size_t pos = 0;
  while (pos < spec.size()) {
    size_t end = spec.find(',', pos);
    if (end == std::string::npos) end = spec.size();
    std::string item = spec.substr(pos, end - pos);
    const int column = static_cast<int>(pos) + 1;
    pos = end + 1;
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    if (item.empty()) continue;
    const bool negated = item[0] == '!';
    const size_t eq = item.find('=');
    const std::string name =
        item.substr(negated ? 1 : 0, eq == std::string::npos ? std::string::npos : eq - (negated ? 1 : 0));
    const auto id = schema.Find(name);
    if (!id) throw InputError({where, 0, column}, "unknown monitor '" + name + "' (see `mbl monitors`)");
    const MonitorInfo& info = schema.info(*id);
    if (!info.definition.empty()) {
      throw InputError({where, 0, column},
                       "'" + name + "' is defined in the table (" + info.definition + "): set the monitors it reads");
    }
    if (info.kind == MonitorKind::kBool) {
      if (eq != std::string::npos) {
        throw InputError({where, 0, column}, "'" + name + "' is a boolean monitor: write NAME or !NAME");
      }
      values.SetBool(schema.slot(*id), !negated);
      continue;
    }
    if (negated || eq == std::string::npos) {
      throw InputError({where, 0, column}, "'" + name + "' is a scalar monitor: write " + name + "=NUMBER");
    }
    const std::string number = item.substr(eq + 1);
    double v = 0;
    const auto [p, ec] = std::from_chars(number.data(), number.data() + number.size(), v);
    if (ec != std::errc() || p != number.data() + number.size() || !std::isfinite(v)) {
      throw InputError({where, 0, column}, "expected a number for " + name + ", got '" + number + "'");
    }
    values.SetScalar(schema.slot(*id), static_cast<float>(v));
  }
  return values;
}

// The table-defined monitors' values: {"NAME": true | number}.
nlohmann::json TableMonitorValues(const RuleTable& table, const MonitorValues& values) {
  nlohmann::json out = nlohmann::json::object();
  for (int i = 0; i < table.monitors().size(); ++i) {
    const TableMonitor& m = table.monitors().monitor(i);
    if (m.kind == MonitorKind::kBool) {
      out[m.name] = values.Bool(m.slot);
    } else {
      out[m.name] = values.Scalar(m.slot);
    }
  }
  return out;
}

void RunSelect(const SelectOptions& o) {
  const Vocabulary vocab = BuiltinVocabulary(*o.vocabulary);
  const RuleTable table = RuleTable::Load(o.file, vocab);
  MonitorValues values = ParseSituation(o.set, table);
  // One instant: a monitor held `for` a time is false here.
  TableMonitorEvaluator(table.monitors()).Evaluate(0.0, values);
  const Selector selector(table, table.schema());
  Rng rng(o.seed);
  Decision first, d;
  selector.Evaluate(values, d);
  std::vector<int64_t> counts(selector.size(), 0);
  for (int64_t i = 0; i < o.draws; ++i) {
    selector.Draw(rng, d);
    if (d.chosen >= 0) ++counts[d.chosen];
    if (i == 0) first = d;
  }
  if (o.draws == 0) first = d;

  if (o.json) {
    nlohmann::json j = DecisionToJson(first, selector);
    j["table"] = o.file;
    j["seed"] = o.seed;
    j["draws"] = o.draws;
    j["table_monitors"] = TableMonitorValues(table, values);
    for (int r = 0; r < selector.size(); ++r) {
      j["rules"][r]["count"] = counts[r];
      j["rules"][r]["line"] = table.line_of(r);
      j["rules"][r]["comment"] = table.rule(r).comment;
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  for (const auto& [name, value] : TableMonitorValues(table, values).items()) {
    std::cout << "monitor " << name << " = " << value.dump() << "  ("
              << table.schema().info(*table.schema().Find(name)).definition << ")\n";
  }
  std::cout << std::left << std::setw(4) << "#" << std::setw(8) << "action" << std::setw(7) << "level" << std::setw(10)
            << "weight" << std::setw(16) << "status" << std::setw(9) << "prob";
  if (o.draws > 1) std::cout << std::setw(10) << "count";
  std::cout << "comment\n";
  for (int r = 0; r < selector.size(); ++r) {
    std::ostringstream prob, weight;
    prob << std::fixed << std::setprecision(3) << first.Probability(r);
    weight << std::setprecision(5) << first.Weight(r);
    std::cout << std::left << std::setw(4) << r << std::setw(8) << selector.action(r) << std::setw(7)
              << selector.level(r) << std::setw(10) << weight.str() << std::setw(16) << ToString(first.status[r])
              << std::setw(9) << prob.str();
    if (o.draws > 1) std::cout << std::setw(10) << counts[r];
    std::cout << table.rule(r).comment << "\n";
  }
  if (first.chosen < 0) {
    std::cout << "no rule applies: action '-' (continue)\n";
  } else {
    std::cout << "chosen: rule " << first.chosen << " (" << selector.ChosenAction(first) << ", level " << first.level
              << ") with draw " << first.draw << "\n";
  }
}

}  // namespace

void AddSelectCommand(CLI::App& app) {
  auto o = std::make_shared<SelectOptions>();
  auto* cmd = app.add_subcommand("select",
                                 "Evaluate one hand-set situation against a table and draw from the wheel of fortune");
  cmd->add_option("FILE", o->file, "The .mbt table")->required();
  cmd->add_option("--set", o->set, "Monitor states: 'NAME,!NAME,SCALAR=3.5,...' (unnamed: false / 0)");
  cmd->add_option("--draws", o->draws, "Number of draws to count")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", o->seed, "Seed of the random generator");
  cmd->add_flag("--json", o->json, "Print JSON");
  o->vocabulary = AddVocabularyOption(*cmd);
  cmd->callback([o] { RunSelect(*o); });
}

}  // namespace mbl::app
