#pragma once
// Goal-modules: GoalModule (Tick, Status, Reason, Describe), ModuleStatus and FailReason (what the
// planner hears), RuleEngine<Input> (monitors, the table's own monitors and selection, every tick),
// record::Frame (what Describe fills for recordings, `why` and the console).
#include "record/frame.h"
#include "run/goal_module.h"
#include "run/rule_engine.h"
