#pragma once
// The navigation actions (dissertation 2.4.4), registered as types like the monitors: each has
// a name, a description, whether it moves the robot, and how it executes — setting an interim
// goal (a heading or a point in the odometry frame) or a camera command. Angles and lengths come
// from NavConfig. `mbl actions` lists them; rules name them; the selector hands back their id.
#include <cstdint>
#include <string_view>

#include "core/action.h"
#include "core/rng.h"
#include "nav/nav_config.h"
#include "nav/nav_state.h"
#include "perception/perception.h"

namespace mbl {

/// An action's id: its index in NavigationActions().
enum class NavAction : uint8_t {
  kMG,
  kCL,
  kCC,
  kCR,
  kRL180,
  kRL90,
  kRLL,
  kRL,
  kRR,
  kRRR,
  kRR90,
  kRR180,
  kFL,
  kMC,
  kFR,
  kSL,
  kSC,
  kSR,
  kMM,
  kMX,
  kStop,
  kSuspend,
  kLearn,
  kContinue,
};
inline constexpr int kNavActionCount = static_cast<int>(NavAction::kContinue) + 1;
constexpr int Id(NavAction a) { return static_cast<int>(a); }

/// Every navigation action's name, description and motion flag, in NavAction order.
const ActionSet& NavigationActions();
/// The action's name ("MX", "-", ...).
std::string_view ActionName(int id);

/// What an action reads and changes when it executes.
struct ActionContext {
  NavState& state;
  const Perception& perception;
  const NavConfig& config;
  Rng& rng;
};

/// Performs action `id`. Returns false when it could not do anything in this situation (e.g. FL
/// with no area of interest on the left); the state is then unchanged.
bool ExecuteAction(int id, const ActionContext& context);

/// Ends the current motion goal (reached, cancelled or stopped) at the state's time.
void EndMotionGoal(NavState& state);

}  // namespace mbl
