#pragma once
// MBL's SDK: everything an extension needs (docs/extending.md).
#include "mbl/action.h"
#include "mbl/goal_module.h"
#include "mbl/monitor.h"
#include "mbl/registry.h"
#include "mbl/robot.h"
#include "mbl/rules.h"
#include "mbl/version.h"
