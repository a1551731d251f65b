#pragma once
// Actions: ActionInfo and ActionSet, the names a rule may name. What an action does is your
// goal-module's: it executes the id RuleEngine::Decide returns.
#include "core/action.h"
