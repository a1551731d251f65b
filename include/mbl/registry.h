#pragma once
// Registering an extension and running MBL's command line with it: Registry (vocabularies and
// goal-module types by name), ModuleType and ModuleContext (what a factory gets), PlanMemory (what
// a plan's modules share), Builtins() (MBL's own navigation) and Main() (the whole command line).
#include "app/builtins.h"
#include "plan/planner.h"
#include "plan/registry.h"
