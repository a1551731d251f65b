#include "core/monitor.h"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace mbl {

int MonitorSchema::Add(MonitorInfo info) {
  if (info.name.empty()) throw MonitorGraphError("a monitor needs a name");
  if (by_name_.contains(info.name)) throw MonitorGraphError("monitor '" + info.name + "' registered twice");
  const int id = size();
  by_name_.emplace(info.name, id);
  slots_.push_back(info.kind == MonitorKind::kBool ? bool_count_++ : scalar_count_++);
  infos_.push_back(std::move(info));
  return id;
}

std::optional<int> MonitorSchema::Find(std::string_view name) const {
  const auto it = by_name_.find(std::string(name));
  if (it == by_name_.end()) return std::nullopt;
  return it->second;
}

std::vector<int> MonitorSchema::EvaluationOrder() const {
  // Depth-first topological sort; registration order is kept where dependencies allow, so the
  // order is deterministic and readable.
  enum class Mark : uint8_t { kNew, kActive, kDone };
  std::vector<Mark> mark(infos_.size(), Mark::kNew);
  std::vector<int> order, stack;
  order.reserve(infos_.size());
  std::function<void(int)> visit = [&](int id) {
    if (mark[id] == Mark::kDone) return;
    if (mark[id] == Mark::kActive) {
      std::string cycle;
      auto from = std::find(stack.begin(), stack.end(), id);
      for (auto it = from; it != stack.end(); ++it) cycle += infos_[*it].name + " -> ";
      throw MonitorGraphError("monitor dependency cycle: " + cycle + infos_[id].name);
    }
    mark[id] = Mark::kActive;
    stack.push_back(id);
    for (const std::string& dep : infos_[id].reads) {
      const auto dep_id = Find(dep);
      if (!dep_id) {
        throw MonitorGraphError("monitor '" + infos_[id].name + "' reads unknown monitor '" + dep + "'");
      }
      visit(*dep_id);
    }
    stack.pop_back();
    mark[id] = Mark::kDone;
    order.push_back(id);
  };
  for (int id = 0; id < size(); ++id) visit(id);
  return order;
}

MonitorRef::MonitorRef(const MonitorSchema& schema, std::string_view name) {
  const auto id = schema.Find(name);
  if (!id) throw MonitorGraphError("reference to unknown monitor '" + std::string(name) + "'");
  slot_ = schema.slot(*id);
}

nlohmann::json MonitorsToJson(const MonitorSchema& schema) {
  nlohmann::json out = nlohmann::json::array();
  for (int id = 0; id < schema.size(); ++id) {
    const MonitorInfo& m = schema.info(id);
    out.push_back({{"name", m.name},
                   {"kind", m.kind == MonitorKind::kBool ? "bool" : "scalar"},
                   {"slot", schema.slot(id)},
                   {"unit", m.unit},
                   {"description", m.description},
                   {"reads", m.reads}});
    if (!m.definition.empty()) out.back()["definition"] = m.definition;
  }
  return out;
}

}  // namespace mbl
