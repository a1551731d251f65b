// mbl::Main: the command line. `mbl --help` lists every command, `mbl CMD --help` its options.
// The `mbl` executable is Main over Builtins() (mbl_main.cc); a user's executable is Main over a
// registry with their own vocabulary and goal-modules added (builtins.h).
#include <cmath>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

#include "app/builtins.h"
#include "app/commands.h"
#include "app/report.h"
#include "batch/batch.h"
#include "core/error.h"

namespace mbl::app {
int& ExitCode() {
  static int code = 0;
  return code;
}
namespace {
const Registry* current_registry = nullptr;
}  // namespace

const Registry& CurrentRegistry() {
  static const Registry builtins = Builtins();  // (library users that never called Main)
  return current_registry ? *current_registry : builtins;
}

const ModuleType& FindModuleType(const std::string& name, const std::string& where) {
  if (const ModuleType* type = CurrentRegistry().FindModule(name)) return *type;
  throw InputError({where, 0, 0}, "unknown goal-module '" + name + "' (expected " + CurrentRegistry().ModuleNames() +
                                      "; see `mbl modules`)");
}

namespace {

// Every option that takes a value rejects an empty one, and every number option NaN and the
// infinities (CLI11 reads "nan" and "inf" as numbers, and NaN passes every range check): one
// walk over all commands here, so no option can be added without them.
void RequireMeaningfulValues(CLI::App& app) {
  static const CLI::Validator non_empty(
      [](std::string& value) { return value.empty() ? std::string("an empty value is not allowed") : std::string(); },
      "", "NONEMPTY");
  static const CLI::Validator finite(
      [](std::string& value) {
        double v = 0;
        if (CLI::detail::lexical_cast(value, v) && !std::isfinite(v))
          return "expected a finite number, got '" + value + "'";
        return std::string();
      },
      "", "FINITE");
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size_max() == 0) continue;  // a flag
    option->check(non_empty);
    if (option->get_type_name().find("FLOAT") != std::string::npos) option->check(finite);
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) RequireMeaningfulValues(*sub);
}

}  // namespace
}  // namespace mbl::app

namespace {
int Run(int argc, char** argv, const mbl::Registry& registry) {
  mbl::app::current_registry = &registry;
  mbl::app::SetCommandLine(argc, argv);
  mbl::app::ExitCode() = 0;
  CLI::App app{"MBL: multimodal behaviour learning for mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", MBL_VERSION);
  mbl::app::AddCheckCommand(app);
  mbl::app::AddSelectCommand(app);
  mbl::app::AddMonitorsCommand(app);
  mbl::app::AddActionsCommand(app);
  mbl::app::AddModulesCommand(app);
  mbl::app::AddRunCommand(app);
  mbl::app::AddEvalCommand(app);
  mbl::app::AddWhyCommand(app);
  mbl::app::AddPathCommand(app);
  mbl::app::AddReplayCommand(app);
  mbl::app::AddExportCommand(app);
  mbl::app::AddPlanCommand(app);
  mbl::app::AddSceneCommand(app);
  mbl::app::AddDrawCommand(app);
  mbl::app::AddRenderCommand(app);
  mbl::app::AddDriveCommand(app);
  mbl::app::AddPerceiveCommand(app);
  mbl::app::AddLearnCommand(app);
  mbl::app::AddDemoCommand(app);
  mbl::app::AddConsoleCommand(app);
  mbl::app::AddServeCommand(app);
  mbl::app::AddCalibrateCommand(app);
  mbl::app::RequireMeaningfulValues(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 uses exit code 0 for --help; usage errors become 2 like every other bad input.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const mbl::InputError& e) {
    // A table error lists every problem, one per line.
    std::istringstream lines(e.what());
    for (std::string line; std::getline(lines, line);) std::cerr << "error: " << line << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return mbl::app::ExitCode();
}
}  // namespace

int mbl::Main(int argc, char** argv, const Registry& registry) {
  const int code = Run(argc, argv, registry);
  mbl::batch::Shutdown(code);  // (MPI, when a batch started it)
  return code;
}
