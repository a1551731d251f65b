#pragma once
// Behaviour tables: RuleTable (.mbt files with rules and `monitor NAME = ...` lines), Vocabulary,
// Selector and Decision (the wheel of fortune, with every rule's status, weight and probability).
#include "core/rule.h"
#include "core/selector.h"
#include "core/table_monitor.h"
