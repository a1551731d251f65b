// One full engine tick: monitor evaluation over precomputed inputs + selection (evaluate,
// level, draw). Issue targets: <= 1 us for 44 rules / 40 monitors, <= 50 us for 10,000 rules /
// 1,000 monitors; a table-defined monitor at most ~20 ns a tick (BM_TableMonitors, 100 of them).
// Run: build/release/bench/mbl_bench_engine --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "core/monitor.h"
#include "core/rule.h"
#include "core/selector.h"

namespace mbl {
namespace {

// A precomputed tick input: one number per monitor.
struct Inputs {
  const float* values = nullptr;
};

struct Engine {
  MonitorRegistry<Inputs> registry;
  ActionSet actions;
  std::unique_ptr<RuleTable> table;
  std::unique_ptr<Selector> selector;
  std::unique_ptr<MonitorBank<Inputs>> bank;
  std::vector<std::vector<float>> ticks;  // cycled so branches don't learn one situation
};

// 20% scalar monitors (the input itself), 80% boolean thresholds; each boolean also reads the
// previous monitor so the dependency order is non-trivial. Rules have 1-4 support terms, levels
// 0/50/100 and a third of them weight functions.
std::unique_ptr<Engine> MakeEngine(int monitors, int rules) {
  auto e = std::make_unique<Engine>();
  std::mt19937_64 rng(12345);
  std::vector<std::string> bools, scalars;
  for (int i = 0; i < monitors; ++i) {
    const std::string name = "M" + std::to_string(i);
    if (i % 5 == 0) {
      e->registry.Add(MonitorInfo{name, MonitorKind::kScalar, "", "", {}},
                      [i](const Inputs& in, const MonitorValues&) { return double{in.values[i]}; });
      scalars.push_back(name);
    } else {
      const double threshold = 0.5;
      e->registry.Add(
          MonitorInfo{name, MonitorKind::kBool, "", "", {"M" + std::to_string(i - 1)}},
          [i, threshold](const Inputs& in, const MonitorValues&) { return in.values[i] > threshold ? 1.0 : 0.0; });
      bools.push_back(name);
    }
  }
  for (const char* a : {"A", "B", "C", "D", "-"}) e->actions.Add({a, "", true});
  std::string text;
  std::uniform_int_distribution<size_t> pick_bool(0, bools.size() - 1), pick_scalar(0, scalars.size() - 1);
  for (int r = 0; r < rules; ++r) {
    text += std::string(1, static_cast<char>('A' + r % 4)) + " " + std::to_string(50 * (rng() % 3)) + " ";
    if (r % 3 == 0) {
      text += "=" + scalars[pick_scalar(rng)] + ":1@0,5@0.5,2@1";
    } else {
      text += std::to_string(1 + rng() % 10);
    }
    const int terms = 1 + static_cast<int>(rng() % 4);
    std::vector<size_t> used;
    for (int t = 0; t < terms; ++t) {
      const size_t b = pick_bool(rng);
      if (std::find(used.begin(), used.end(), b) != used.end()) continue;
      used.push_back(b);
      text += (rng() % 2 ? " !" : " ") + bools[b];
    }
    text += " ; rule " + std::to_string(r) + "\n";
  }
  e->table = std::make_unique<RuleTable>(RuleTable::Parse(text, "bench", {&e->registry.schema(), &e->actions}));
  e->selector = std::make_unique<Selector>(*e->table, e->registry.schema());
  e->bank = std::make_unique<MonitorBank<Inputs>>(e->registry.Instantiate());
  std::uniform_real_distribution<float> u(0, 1);
  e->ticks.resize(64);
  for (auto& tick : e->ticks) {
    tick.resize(monitors);
    for (float& v : tick) v = u(rng);
  }
  return e;
}

void BM_Tick(benchmark::State& state) {
  const auto e = MakeEngine(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  MonitorValues values = e->bank->MakeValues();
  Decision decision;
  Rng rng(1);
  size_t i = 0;
  int64_t chosen = 0;
  for (auto _ : state) {
    e->bank->Evaluate(Inputs{e->ticks[i++ & 63].data()}, values);
    e->selector->Select(values, rng, decision);
    chosen += decision.chosen >= 0;
    benchmark::DoNotOptimize(decision.chosen);
  }
  state.counters["chosen_fraction"] = static_cast<double>(chosen) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_Tick)->ArgNames({"monitors", "rules"})->Args({40, 44})->Args({1000, 10000})->Unit(benchmark::kMicrosecond);

// 100 table-defined monitors over the 40 built-in ones of BM_Tick's small engine, in the forms a
// table uses, in equal shares: a threshold; a boolean combination; a held-for threshold; a
// difference against a threshold; a min of two scalars; and a scalar (arithmetic only). Each
// reads what the one before it defined too, so the dependency order is not trivial.
void BM_TableMonitors(benchmark::State& state) {
  const auto e = MakeEngine(40, 44);
  const int count = static_cast<int>(state.range(0));
  std::string text;
  auto scalar = [](int i) { return "M" + std::to_string(5 * (i % 8)); };
  auto boolean = [](int i) { return "M" + std::to_string(5 * (i % 7) + 1); };
  for (int i = 0; i < count; ++i) {
    const std::string name = "T" + std::to_string(i), previous = i ? "T" + std::to_string(i - 1) : boolean(i);
    switch (i % 6) {
      case 0: text += "monitor " + name + " = " + scalar(i) + " < 0.5\n"; break;
      case 1: text += "monitor " + name + " = " + previous + " & !" + boolean(i) + "\n"; break;
      case 2: text += "monitor " + name + " = " + scalar(i) + " > 0.25 for 2s\n"; break;
      case 3:
        text += "monitor " + name + " = " + scalar(i) + " - " + scalar(i + 1) + " > 0.1 | " + previous + "\n";
        break;
      case 4: text += "monitor " + name + " = min(" + scalar(i) + ", " + scalar(i + 3) + ") <= 0.3\n"; break;
      default: text += "monitor " + name + " = abs(" + scalar(i) + " - " + scalar(i + 2) + ") * 1000\n"; break;
    }
  }
  const RuleTable table = RuleTable::Parse(text, "bench", {&e->registry.schema(), &e->actions});
  // The built-in monitors' values of 64 ticks, cycled; each tick's table monitors overwrite
  // only their own slots.
  std::vector<MonitorValues> ticks(64, MonitorValues(table.schema()));
  for (size_t t = 0; t < ticks.size(); ++t) e->bank->Evaluate(Inputs{e->ticks[t].data()}, ticks[t]);
  TableMonitorEvaluator monitors(table.monitors());
  size_t i = 0;
  double time = 0;
  for (auto _ : state) {
    MonitorValues& values = ticks[i++ & 63];
    monitors.Evaluate(time, values);
    time += 0.1;
    benchmark::DoNotOptimize(values);
  }
  state.counters["ns_per_monitor"] =
      benchmark::Counter(static_cast<double>(count) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TableMonitors)->ArgName("monitors")->Arg(100)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace mbl
