#include "core/action.h"

#include <stdexcept>

#include <nlohmann/json.hpp>

namespace mbl {

int ActionSet::Add(ActionInfo info) {
  if (info.name.empty()) throw std::logic_error("an action needs a name");
  if (Find(info.name)) throw std::logic_error("action '" + info.name + "' registered twice");
  actions_.push_back(std::move(info));
  return size() - 1;
}

std::optional<int> ActionSet::Find(std::string_view name) const {
  for (int i = 0; i < size(); ++i) {
    if (actions_[i].name == name) return i;
  }
  return std::nullopt;
}

nlohmann::json ActionsToJson(const ActionSet& actions) {
  nlohmann::json out = nlohmann::json::array();
  for (const ActionInfo& a : actions.all())
    out.push_back({{"name", a.name}, {"description", a.description}, {"motion", a.motion}});
  return out;
}

}  // namespace mbl
