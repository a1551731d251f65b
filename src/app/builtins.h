#pragma once
// The registry the `mbl` command line starts from, and the command line itself as a function, so
// that a user's executable is MBL's whole command line with their own vocabulary and modules.
#include "plan/registry.h"

namespace mbl {

/// MBL's own vocabularies and goal-modules: "navigation" (find_goal, return_to_start: A1) and
/// "example" (tables/example.mbt's hand-set situation, for `select` and `check`).
Registry Builtins();

/// Registers the navigation vocabulary and its goal-modules, as any extension registers its own.
void RegisterNavigation(Registry& registry);

/// The `mbl` command line over `registry`: parses argv, runs the command and returns the exit
/// code (0 success, 1 a goal not reached, 2 bad input).
int Main(int argc, char** argv, const Registry& registry);

namespace app {
/// The registry Main runs with (the commands' callbacks resolve names in it).
const Registry& CurrentRegistry();
/// The goal-module type `name` names; InputError naming `where` and the registered ones.
const ModuleType& FindModuleType(const std::string& name, const std::string& where = "--module");
}  // namespace app

}  // namespace mbl
