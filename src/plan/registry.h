#pragma once
// Registry: the names a command line knows. Vocabularies (the monitors and actions a table may
// name) and goal-module types (what `run --module`, a plan's steps and `check --module` resolve).
// MBL's own navigation registers here exactly as a user's extension does (docs/extending.md):
//
//   int main(int argc, char** argv) {
//     mbl::Registry registry = mbl::Builtins();  // navigation, the example vocabulary
//     my::Register(registry);                    // your vocabulary and goal-modules
//     return mbl::Main(argc, argv, registry);    // the whole `mbl` command line
//   }
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/rng.h"
#include "core/rule.h"
#include "plan/planner.h"
#include "robot/robot_spec.h"
#include "run/goal_module.h"

namespace mbl {

/// What a goal-module type's factory gets to make one module.
struct ModuleContext {
  const std::string& name;           ///< the module's name: --module's, or the plan step's
  const RobotSpec& robot;            ///< the robot it drives (sensors, mounting, limits)
  const RuleTable& table;            ///< its rules, validated against its type's vocabulary
  Rng& rng;                          ///< the run's one random generator; outlives the module
  std::optional<double> time_limit;  ///< s, simulated (kTimedOut after it); nullopt = the module's own
  const PlanMemory* plan;            ///< where the plan started; nullptr outside a plan
  /// What the modules before it knew (a plan's earlier steps, or `--map-in`); nullptr: nothing.
  const WorldMemory* memory;
  const std::string& settings;  ///< the module's settings file (--config); "" = its own default
  /// Named run options (`--driver`, `--qtable`, ...) for the modules that read them.
  const std::map<std::string, std::string>& options;
};

/// What `mbl eval` checks against the simulator's ground truth when a goal-module reports success
/// (a reported success the truth denies is a false success).
enum class SuccessTruth : uint8_t {
  kNone,         ///< nothing: eval cannot score the module
  kRobotAtGoal,  ///< the robot within 0.5 m of a red goal can (find_goal)
  kBoxAtTarget,  ///< the push box's centre inside the scene's target zone (push_box)
};

struct ModuleType {
  std::string name;         ///< e.g. "find_goal"; what --module and a recipe's `module:` name
  std::string description;  ///< one line (`mbl modules`)
  std::string vocabulary;   ///< the registered vocabulary its tables are written in
  std::string rules;        ///< its table when none is given (a path, or builtin:...); "" = --rules required
  /// Makes a module; throws InputError for bad settings.
  std::function<std::unique_ptr<GoalModule>(const ModuleContext&)> make;
  SuccessTruth truth = SuccessTruth::kNone;  ///< how `mbl eval` scores it
};

struct VocabularyType {
  std::string name;         ///< e.g. "navigation"; what --vocabulary names
  std::string description;  ///< one line
  Vocabulary vocabulary;    ///< its monitors and actions; they must outlive the registry (statics)
};

class Registry {
 public:
  /// Adds a vocabulary; std::logic_error for a duplicate name or a missing schema or action set.
  void AddVocabulary(VocabularyType vocabulary);
  /// Adds a goal-module type; std::logic_error for a duplicate name, no factory or an unknown
  /// vocabulary (add the vocabulary first).
  void AddModule(ModuleType module);

  const VocabularyType* FindVocabulary(std::string_view name) const;
  const ModuleType* FindModule(std::string_view name) const;
  const std::vector<VocabularyType>& vocabularies() const { return vocabularies_; }
  const std::vector<ModuleType>& modules() const { return modules_; }
  /// "navigation | example": for messages and --help.
  std::string VocabularyNames() const;
  std::string ModuleNames() const;

 private:
  std::vector<VocabularyType> vocabularies_;
  std::vector<ModuleType> modules_;
};

}  // namespace mbl
