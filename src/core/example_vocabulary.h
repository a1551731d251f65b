#pragma once
// The example vocabulary: a small documented set of monitors over a hand-set situation
// (three range readings, a goal bearing, a battery level) and a few actions named as the
// navigation's (without behaviour: src/nav registers the real ones). It lets tables be written, checked and unit-tested with `mbl select` before any
// robot exists; tables/example.mbt uses it.
#include "core/action.h"
#include "core/monitor.h"
#include "core/rule.h"

namespace mbl {

/// What the example monitors read. Distances in metres, bearing in degrees (left positive).
struct ExampleSituation {
  double front = 2.0;  ///< m, free distance ahead
  double left = 2.0;   ///< m, free distance to the left
  double right = 2.0;  ///< m, free distance to the right
  bool goal_visible = false;
  double goal_bearing = 0.0;  ///< deg, anticlockwise from ahead
  double battery = 1.0;       ///< fraction of full charge
};

const MonitorRegistry<ExampleSituation>& ExampleMonitors();
/// The example's actions: MG, RL180, ..., STOP and "-" (continue).
const ActionSet& ExampleActions();
/// ExampleMonitors' schema with ExampleActions.
Vocabulary ExampleVocabulary();

}  // namespace mbl
