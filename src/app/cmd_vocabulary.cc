// `mbl monitors` and `mbl actions`: what a table may name, so nobody has to read the source.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/vocabulary.h"
#include "core/example_vocabulary.h"
#include "nav/navigation_module.h"

namespace mbl::app {

Vocabulary BuiltinVocabulary(const std::string& name) {
  if (const VocabularyType* v = CurrentRegistry().FindVocabulary(name)) return v->vocabulary;
  throw InputError({"--vocabulary", 0, 0}, "expected " + CurrentRegistry().VocabularyNames() + ", got '" + name + "'");
}

std::shared_ptr<std::string> AddVocabularyOption(CLI::App& cmd) {
  auto name = std::make_shared<std::string>("navigation");
  cmd.add_option("--vocabulary", *name, "Monitors and actions: " + CurrentRegistry().VocabularyNames())
      ->capture_default_str();
  return name;
}

void AddMonitorsCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("monitors", "List every registered monitor: name, kind, unit, description, dependencies");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  auto vocabulary = AddVocabularyOption(*cmd);
  auto table_file = std::make_shared<std::string>();
  cmd->add_option("--table", *table_file, "A .mbt table: its own monitors (`monitor NAME = ...`) are listed too");
  cmd->callback([json, vocabulary, table_file] {
    std::optional<RuleTable> table;
    if (!table_file->empty()) table = RuleTable::Load(*table_file, BuiltinVocabulary(*vocabulary));
    const MonitorSchema& schema = table ? table->schema() : *BuiltinVocabulary(*vocabulary).monitors;
    if (*json) {
      std::cout << MonitorsToJson(schema).dump(2) << "\n";
      return;
    }
    size_t width = 0;
    for (int i = 0; i < schema.size(); ++i) width = std::max(width, schema.info(i).name.size());
    for (int i = 0; i < schema.size(); ++i) {
      const MonitorInfo& m = schema.info(i);
      std::string kind = m.kind == MonitorKind::kBool ? "bool" : "scalar";
      if (!m.unit.empty()) kind += " [" + m.unit + "]";
      std::cout << std::left << std::setw(static_cast<int>(width) + 2) << m.name << std::setw(18) << kind
                << m.description;
      if (!m.definition.empty() && m.definition != m.description) std::cout << "  = " << m.definition;
      if (!m.definition.empty()) {
        std::cout << "  (table)\n";
        continue;
      }
      if (!m.reads.empty()) {
        std::cout << "  (reads";
        for (const std::string& r : m.reads) std::cout << " " << r;
        std::cout << ")";
      }
      std::cout << "\n";
    }
  });
}

void AddActionsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("actions", "List every registered action: name, description");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  auto vocabulary = AddVocabularyOption(*cmd);
  cmd->callback([json, vocabulary] {
    const ActionSet& actions = *BuiltinVocabulary(*vocabulary).actions;
    if (*json) {
      std::cout << ActionsToJson(actions).dump(2) << "\n";
      return;
    }
    for (const ActionInfo& a : actions.all()) {
      std::cout << std::left << std::setw(9) << a.name << a.description << (a.motion ? "" : " (not motion)") << "\n";
    }
  });
}

void AddModulesCommand(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("modules", "List every registered goal-module type: name, vocabulary, table, description");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "Print JSON");
  cmd->callback([json] {
    nlohmann::json out = nlohmann::json::array();
    for (const ModuleType& m : CurrentRegistry().modules()) {
      out.push_back(
          {{"name", m.name}, {"vocabulary", m.vocabulary}, {"rules", m.rules}, {"description", m.description}});
    }
    if (*json) {
      std::cout << out.dump(2) << "\n";
      return;
    }
    for (const ModuleType& m : CurrentRegistry().modules()) {
      std::cout << std::left << std::setw(18) << m.name << std::setw(14) << m.vocabulary << m.description << "\n";
    }
  });
}

}  // namespace mbl::app
