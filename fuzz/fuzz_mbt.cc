// libFuzzer target for the .mbt table parser, monitor definitions included: any input either
// parses (and then round-trips exactly, its monitors evaluate and it compiles into a selector)
// or throws TableError; nothing else.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/example_vocabulary.h"
#include "core/rule.h"
#include "core/selector.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const mbl::Vocabulary vocab = mbl::ExampleVocabulary();
  try {
    const mbl::RuleTable table = mbl::RuleTable::Parse(text, "fuzz.mbt", vocab);
    if (table.Save() != text) std::abort();
    const mbl::Selector selector(table, table.schema());
    mbl::MonitorValues values(table.schema());
    mbl::TableMonitorEvaluator monitors(table.monitors());
    for (int tick = 0; tick < 3; ++tick) monitors.Evaluate(0.5 * tick, values);
    mbl::Rng rng(1);
    mbl::Decision d;
    selector.Select(values, rng, d);
    // The wheel of fortune is a distribution: a finite total, probabilities summing to one.
    if (!std::isfinite(d.total_weight)) std::abort();
    if (d.total_weight > 0) {
      double sum = 0;
      for (int i = 0; i < table.size(); ++i) sum += d.Probability(i);
      if (std::fabs(sum - 1.0) > 1e-9) std::abort();
    }
  } catch (const mbl::TableError&) {}
  return 0;
}
