#pragma once
// The push application (A2, dissertation 2.1.1): push a blue box to the target zone that a green
// post marks. A goal-module built only on MBL's public SDK, exactly as a user's extension:
// perception (sight.h) feeds a small world model, C++ monitors read it, tables/push.mbt's rules
// (and its own table-defined monitors) choose among the pushing actions, and the module reports
// success or why it failed (box_not_found, target_not_found, box_lost, box_jammed) to a planner.
#include <mbl/mbl.h>

namespace mbl::push {

/// Adds the "push" vocabulary and the goal-modules `push_box` and `find_box` (which only looks
/// until it has seen both; its memory tells push_box where they are). Table: builtin:tables/push.mbt.
void Register(Registry& registry);

/// What the module knows of the box and target it is built for (the `.sim` lines `box` and
/// `target`; sim/world.h has the same figures for the simulator).
inline constexpr double kBoxSide = 0.15;       ///< m (6 cm tall: the camera sees over it)
inline constexpr double kPostHeight = 0.25;    ///< m, the target's post
inline constexpr double kPostDiameter = 0.06;  ///< m

}  // namespace mbl::push
