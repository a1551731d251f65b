#include "core/selector.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cmath>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <nlohmann/json.hpp>

namespace mbl {

const char* ToString(RuleStatus status) {
  switch (status) {
    case RuleStatus::kNotApplicable: return "not_applicable";
    case RuleStatus::kZeroWeight: return "zero_weight";
    case RuleStatus::kApplicable: return "applicable";
    case RuleStatus::kCompeting: return "competing";
    case RuleStatus::kChosen: return "chosen";
  }
  return "?";
}

Selector::Selector(const RuleTable& table, const MonitorSchema& schema, const ActionSet* actions) {
  const int n = table.size();
  levels_.reserve(n);
  weights_.reserve(n);
  actions_.reserve(n);
  action_ids_.reserve(n);
  if (actions) continue_id_ = actions->Find(continue_).value_or(-1);
  std::vector<std::pair<int, int>> vetoes;  // (2 * slot + value, rule)
  for (int r = 0; r < n; ++r) {
    const Rule& rule = table.rule(r);
    for (const SupportTerm& term : rule.support) {
      const auto id = schema.Find(term.monitor);
      if (!id) throw MonitorGraphError("rule " + std::to_string(r) + " names unknown monitor " + term.monitor);
      // The value that contradicts this term vetoes the rule.
      vetoes.push_back({2 * schema.slot(*id) + (term.required ? 0 : 1), r});
    }
    levels_.push_back(rule.level);
    actions_.push_back(rule.action);
    const std::optional<int> action = actions ? actions->Find(rule.action) : std::nullopt;
    if (actions && !action)
      throw MonitorGraphError("rule " + std::to_string(r) + " names unknown action " + rule.action);
    action_ids_.push_back(action.value_or(-1));
    const auto first = static_cast<uint32_t>(points_.size());
    if (rule.weight.is_function()) {
      const auto id = schema.Find(rule.weight.scalar);
      if (!id) throw MonitorGraphError("rule " + std::to_string(r) + " names unknown monitor " + rule.weight.scalar);
      points_.insert(points_.end(), rule.weight.points.begin(), rule.weight.points.end());
      weights_.push_back({schema.slot(*id), first, static_cast<uint32_t>(rule.weight.points.size())});
      constant_.push_back(0);
      is_function_.push_back(1);
    } else {
      weights_.push_back({-1, first, 0});
      constant_.push_back(rule.weight.constant);
      is_function_.push_back(0);
    }
  }
  std::sort(vetoes.begin(), vetoes.end());  // by (slot, value), rules in order within
  veto_begin_.assign(2 * static_cast<size_t>(schema.bool_count()) + 1, 0);
  for (const auto& [key, rule] : vetoes) ++veto_begin_[key + 1];
  for (size_t k = 1; k < veto_begin_.size(); ++k) veto_begin_[k] += veto_begin_[k - 1];
  veto_rules_.reserve(vetoes.size());
  for (const auto& [key, rule] : vetoes) veto_rules_.push_back(rule);
}

namespace {

// Bit i set when status[i] is kApplicable, for `count` <= 64 statuses.
uint64_t ApplicableMask(const uint8_t* status, int count) {
  constexpr auto kApplicable = static_cast<uint8_t>(RuleStatus::kApplicable);
  uint64_t mask = 0;
  int i = 0;
#ifdef __SSE2__
  const __m128i applicable = _mm_set1_epi8(static_cast<char>(kApplicable));
  for (; i + 16 <= count; i += 16) {
    const __m128i block = _mm_loadu_si128(reinterpret_cast<const __m128i*>(status + i));
    const auto bits = static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(block, applicable)));
    mask |= uint64_t{bits} << i;
  }
#endif
  for (; i < count; ++i) mask |= uint64_t{status[i] == kApplicable} << i;
  return mask;
}

}  // namespace

void Selector::Evaluate(const MonitorValues& values, Decision& out) const {
  const int n = size();
  out.status.resize(n);
  out.weight_.resize(n);
  if (out.scratch_.size() < 2 * static_cast<size_t>(n)) out.scratch_.resize(2 * static_cast<size_t>(n));
  out.draw = -1;
  out.chosen = -1;
  out.competing = 0;
  out.level = 0;
  out.total_weight = 0;
  // 1. Applicability: every rule applies unless one of its support terms is contradicted.
  std::fill(out.status.begin(), out.status.end(), RuleStatus::kApplicable);
  const int slots = static_cast<int>(veto_begin_.size() / 2);
  for (int slot = 0; slot < slots; ++slot) {
    const int key = 2 * slot + (values.Bool(slot) ? 1 : 0);
    for (uint32_t k = veto_begin_[key]; k < veto_begin_[key + 1]; ++k) {
      out.status[veto_rules_[k]] = RuleStatus::kNotApplicable;
    }
  }
  // 2. The applicable rules in rule order, and those of them with a weight function. About a
  //    quarter of the rules apply, so the loop visits set bits of an applicability mask made
  //    16 statuses at a time, not every rule.
  int* list = out.scratch_.data();
  int* functions = list + n;
  int applicable = 0;
  int with_function = 0;
  const auto* status = reinterpret_cast<const uint8_t*>(out.status.data());
  for (int base = 0; base < n; base += 64) {
    uint64_t mask = ApplicableMask(status + base, std::min(64, n - base));
    while (mask != 0) {
      const int r = base + std::countr_zero(mask);
      mask &= mask - 1;
      list[applicable++] = r;
      functions[with_function] = r;
      with_function += is_function_[r];
    }
  }
  // 3. Weights: constants, then the weight functions at their monitors' values.
  for (int i = 0; i < applicable; ++i) out.weight_[list[i]] = constant_[list[i]];
  const float* scalars = values.scalars().data();
  for (int i = 0; i < with_function; ++i) {
    const int r = functions[i];
    const WeightFn& f = weights_[r];
    out.weight_[r] = PiecewiseLinear({points_.data() + f.first_point, f.point_count}, double{scalars[f.scalar_slot]});
  }
  //    Zero weights drop out; the highest remaining level. Branch-free, as which rules apply
  //    changes unpredictably from tick to tick.
  int best = INT_MIN;
  for (int i = 0; i < applicable; ++i) {
    const int r = list[i];
    const bool positive = out.weight_[r] > 0;
    static_assert(static_cast<int>(RuleStatus::kApplicable) == static_cast<int>(RuleStatus::kZeroWeight) + 1);
    out.status[r] = static_cast<RuleStatus>(static_cast<int>(RuleStatus::kZeroWeight) + int{positive});
    best = std::max(best, positive ? levels_[r] : INT_MIN);
  }
  // 4. The competing rules: applicable, positive weight, on the best level.
  int competing = 0;
  for (int i = 0; i < applicable; ++i) {
    const int r = list[i];
    // & rather than &&, and kCompeting = kApplicable + 1: no branch to mispredict.
    static_assert(static_cast<int>(RuleStatus::kCompeting) == static_cast<int>(RuleStatus::kApplicable) + 1);
    const int competes = int{out.status[r] == RuleStatus::kApplicable} & int{levels_[r] == best};
    out.status[r] = static_cast<RuleStatus>(static_cast<int>(out.status[r]) + competes);
    list[competing] = r;
    competing += competes;
  }
  double total = 0;
  for (int i = 0; i < competing; ++i) total += out.weight_[list[i]];
  out.candidates.assign(list, list + competing);
  out.competing = competing;
  out.total_weight = total;
  if (competing == 0) return;
  out.level = best;
}

void Selector::Draw(Rng& rng, Decision& out) const {
  if (out.competing == 0) return;
  // Undo an earlier draw on the same evaluation, so repeated draws are independent.
  if (out.chosen >= 0) out.status[out.chosen] = RuleStatus::kCompeting;
  out.draw = rng.Uniform01();
  const double target = out.draw * out.total_weight;
  double cumulative = 0;
  out.chosen = out.candidates.back();  // also covers rounding at the very top of the wheel
  for (int r : out.candidates) {
    cumulative += out.weight_[r];
    if (target < cumulative) {
      out.chosen = r;
      break;
    }
  }
  out.status[out.chosen] = RuleStatus::kChosen;
}

void Selector::Select(const MonitorValues& values, Rng& rng, Decision& out) const {
  Evaluate(values, out);
  Draw(rng, out);
}

const std::string& Selector::ChosenAction(const Decision& d) const {
  return d.chosen >= 0 ? actions_[d.chosen] : continue_;
}

nlohmann::json DecisionToJson(const Decision& decision, const Selector& selector) {
  nlohmann::json rules = nlohmann::json::array();
  for (int r = 0; r < selector.size(); ++r) {
    rules.push_back({{"index", r},
                     {"action", selector.action(r)},
                     {"level", selector.level(r)},
                     {"status", ToString(decision.status[r])},
                     {"weight", decision.Weight(r)},
                     {"probability", decision.Probability(r)}});
  }
  nlohmann::json j = {{"draw", decision.draw},
                      {"chosen", decision.chosen},
                      {"action", selector.ChosenAction(decision)},
                      {"competing", decision.competing},
                      {"rules", std::move(rules)}};
  j["level"] = decision.chosen >= 0 ? nlohmann::json(decision.level) : nlohmann::json(nullptr);
  return j;
}

}  // namespace mbl
