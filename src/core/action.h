#pragma once
// ActionSet: the registry of action names a rule may name. What an action does belongs to the
// goal-module that executes it; the core only knows names and descriptions.
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mbl {

struct ActionInfo {
  std::string name;         ///< e.g. "RL90"; "-" is "continue"
  std::string description;  ///< one line
  bool motion = true;       ///< false for camera / suspend / continue actions (not "pursuing")
};

class ActionSet {
 public:
  /// Adds an action; throws std::logic_error on a duplicate or empty name.
  int Add(ActionInfo info);
  std::optional<int> Find(std::string_view name) const;
  const ActionInfo& info(int id) const { return actions_[id]; }
  int size() const { return static_cast<int>(actions_.size()); }
  const std::vector<ActionInfo>& all() const { return actions_; }

 private:
  std::vector<ActionInfo> actions_;
};

/// Every action as JSON: name, description, motion (`mbl actions --json`, the console's state).
nlohmann::json ActionsToJson(const ActionSet& actions);

}  // namespace mbl
