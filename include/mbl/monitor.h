#pragma once
// Monitors: MonitorInfo (name, kind, unit, description, what it reads), Monitor<Input> (a monitor
// with memory), MonitorRegistry<Input> (your vocabulary's monitors and their factories),
// MonitorValues and MonitorRef (reading other monitors' values of the same tick).
#include "core/monitor.h"
