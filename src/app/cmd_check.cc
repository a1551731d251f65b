// `mbl check FILE.mbt`: validate a table; exit 0 when valid, 2 with every error otherwise.
#include <iostream>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/vocabulary.h"

namespace mbl::app {

void AddCheckCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check", "Validate a behaviour table (.mbt) against a registered vocabulary of monitors and actions");
  auto file = std::make_shared<std::string>();
  cmd->add_option("FILE", *file, "The .mbt table")->required();
  auto vocabulary = AddVocabularyOption(*cmd);
  auto module = std::make_shared<std::string>();
  cmd->add_option("--module", *module,
                  "Check against this goal-module's vocabulary: " + CurrentRegistry().ModuleNames());
  cmd->callback([file, vocabulary, module] {
    const std::string& name = module->empty() ? *vocabulary : FindModuleType(*module).vocabulary;
    const RuleTable table = RuleTable::Load(*file, BuiltinVocabulary(name));  // throws TableError -> exit 2
    std::cout << *file << ": " << table.size() << " rules";
    if (!table.monitors().empty()) std::cout << ", " << table.monitors().size() << " monitors";
    std::cout << ", valid\n";
  });
}

}  // namespace mbl::app
