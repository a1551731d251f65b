// libFuzzer target for the console's operator commands (docs/console.md): any /command payload
// either parses into fields, and a rule_add's text and support into a rule that a table accepts,
// or throws std::invalid_argument / TableError with a message; nothing else.
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "console/console_protocol.h"
#include "core/example_vocabulary.h"
#include "core/rule.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view payload(reinterpret_cast<const char*>(data), size);
  static const mbl::Vocabulary vocab = mbl::ExampleVocabulary();
  try {
    const mbl::console::CommandArgs a = mbl::console::CommandArgs::Parse(payload);
    if (a.Name().empty() && !a.Has("cmd")) std::abort();  // Parse guarantees a string "cmd"
    // Every accessor the sessions use, on the fields they read.
    for (const char* field :
         {"on", "v", "omega", "name", "file", "text", "index", "level", "weight", "delta", "frame"}) {
      if (!a.Has(field)) continue;
      try {
        (void)a.Bool(field);
      } catch (const std::invalid_argument&) {}
      try {
        (void)a.Number(field);
      } catch (const std::invalid_argument&) {}
      try {
        (void)a.Int(field);
      } catch (const std::invalid_argument&) {}
      try {
        (void)a.String(field);
      } catch (const std::invalid_argument&) {}
    }
    (void)a.StringOr("file", "x");
    const std::vector<mbl::SupportTerm> support = a.Support();
    if (a.Has("text")) {
      mbl::RuleTable table = mbl::RuleTable::Parse("", "fuzz.mbt", vocab);
      const mbl::Rule rule = mbl::RuleTable::ParseCommand(a.String("text"), support, vocab);
      const int index = table.Add(rule);
      // What the console saves must load again as the same rule.
      const mbl::RuleTable again = mbl::RuleTable::Parse(table.Save(), "saved.mbt", vocab);
      if (again.size() != 1 || mbl::FormatRule(again.rule(0)) != mbl::FormatRule(table.rule(index))) std::abort();
    }
  } catch (const std::invalid_argument&) {
  } catch (const mbl::TableError&) {}
  return 0;
}
