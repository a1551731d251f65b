#pragma once
// Monitors: small functions of the sensed state (with their own memory) that report a boolean
// ("there is an area of interest to the left") or a scalar ("distance ahead").
//
// - MonitorSchema: names, kinds, units, descriptions and dependencies; no code. Tables are
//   validated against it, and `mbl monitors` lists it.
// - MonitorRegistry<Input>: the schema plus a factory per monitor (BehaviorTree.CPP style).
// - MonitorBank<Input>: instantiated monitors in dependency order; Evaluate() fills a
//   MonitorValues once per tick without allocating.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace mbl {

enum class MonitorKind : uint8_t { kBool, kScalar };

struct MonitorInfo {
  std::string name;  ///< e.g. "AOI_LEFT"; upper case by convention
  MonitorKind kind = MonitorKind::kBool;
  std::string description;         ///< one line, shown in the console
  std::string unit;                ///< scalars only, e.g. "mm", "deg"; may be empty
  std::vector<std::string> reads;  ///< names of monitors whose values this one reads
  std::string definition = {};     ///< a table-defined monitor's expression ("" for C++ monitors)
};

/// A programming error in the monitor set (cycle, unknown dependency, duplicate name).
class MonitorGraphError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class MonitorSchema {
 public:
  /// Adds a monitor and returns its id. Throws MonitorGraphError on a duplicate name.
  int Add(MonitorInfo info);
  int size() const { return static_cast<int>(infos_.size()); }
  const MonitorInfo& info(int id) const { return infos_[id]; }
  std::optional<int> Find(std::string_view name) const;
  /// Index of the monitor among the booleans or among the scalars (its storage slot).
  int slot(int id) const { return slots_[id]; }
  int bool_count() const { return bool_count_; }
  int scalar_count() const { return scalar_count_; }
  /// Monitor ids in an order where every monitor comes after those it reads.
  /// Throws MonitorGraphError naming the monitors of a cycle or an unknown dependency.
  std::vector<int> EvaluationOrder() const;

 private:
  std::vector<MonitorInfo> infos_;
  std::vector<int> slots_;
  std::unordered_map<std::string, int> by_name_;
  int bool_count_ = 0;
  int scalar_count_ = 0;
};

/// One tick's monitor values: a bit per boolean, a float per scalar.
class MonitorValues {
 public:
  MonitorValues() = default;
  explicit MonitorValues(const MonitorSchema& schema)
      : bits_((schema.bool_count() + 63) / 64, 0), scalars_(schema.scalar_count(), 0.0f) {}
  bool Bool(int slot) const { return (bits_[slot >> 6] >> (slot & 63)) & 1u; }
  void SetBool(int slot, bool value) {
    const uint64_t bit = uint64_t{1} << (slot & 63);
    bits_[slot >> 6] = value ? (bits_[slot >> 6] | bit) : (bits_[slot >> 6] & ~bit);
  }
  float Scalar(int slot) const { return scalars_[slot]; }
  void SetScalar(int slot, float value) { scalars_[slot] = value; }
  std::span<const uint64_t> words() const { return bits_; }
  std::span<const float> scalars() const { return scalars_; }
  void Clear() {
    std::fill(bits_.begin(), bits_.end(), 0);
    std::fill(scalars_.begin(), scalars_.end(), 0.0f);
  }
  friend bool operator==(const MonitorValues&, const MonitorValues&) = default;

 private:
  std::vector<uint64_t> bits_;
  std::vector<float> scalars_;
};

/// Reads other monitors' values of the current tick by name, resolved once at construction.
class MonitorRef {
 public:
  MonitorRef() = default;
  MonitorRef(const MonitorSchema& schema, std::string_view name);
  bool Bool(const MonitorValues& v) const { return v.Bool(slot_); }
  float Scalar(const MonitorValues& v) const { return v.Scalar(slot_); }

 private:
  int slot_ = 0;
};

template <class Input>
class Monitor {
 public:
  virtual ~Monitor() = default;
  /// This tick's value; a boolean monitor returns 0 or 1. `earlier` already holds the values of
  /// every monitor this one declared in MonitorInfo::reads.
  virtual double Evaluate(const Input& input, const MonitorValues& earlier) = 0;
  /// Forgets memory (a new run).
  virtual void Reset() {}
};

template <class Input>
class MonitorBank;

template <class Input>
class MonitorRegistry {
 public:
  /// Makes a fresh monitor; the schema lets it resolve MonitorRefs to what it reads.
  using Factory = std::function<std::unique_ptr<Monitor<Input>>(const MonitorSchema&)>;
  using Fn = std::function<double(const Input&, const MonitorValues&)>;

  void Add(MonitorInfo info, Factory make) {
    schema_.Add(std::move(info));
    factories_.push_back(std::move(make));
  }
  /// A memoryless monitor given by a function.
  void Add(MonitorInfo info, Fn fn) {
    Add(std::move(info),
        [fn = std::move(fn)](const MonitorSchema&) { return std::unique_ptr<Monitor<Input>>(new FnMonitor(fn)); });
  }
  const MonitorSchema& schema() const { return schema_; }
  /// Instantiates every monitor in dependency order (throws MonitorGraphError).
  MonitorBank<Input> Instantiate() const { return MonitorBank<Input>(*this); }

 private:
  friend class MonitorBank<Input>;
  class FnMonitor : public Monitor<Input> {
   public:
    explicit FnMonitor(Fn fn) : fn_(std::move(fn)) {}
    double Evaluate(const Input& in, const MonitorValues& v) override { return fn_(in, v); }

   private:
    Fn fn_;
  };
  MonitorSchema schema_;
  std::vector<Factory> factories_;
};

template <class Input>
class MonitorBank {
 public:
  explicit MonitorBank(const MonitorRegistry<Input>& registry) : schema_(&registry.schema()) {
    for (int id : schema_->EvaluationOrder()) {
      const MonitorInfo& info = schema_->info(id);
      entries_.push_back({registry.factories_[id](*schema_), schema_->slot(id), info.kind});
    }
  }
  /// Evaluates every monitor for this tick. `out` must have been made from the same schema.
  void Evaluate(const Input& input, MonitorValues& out) {
    for (Entry& e : entries_) {
      const double v = e.monitor->Evaluate(input, out);
      if (e.kind == MonitorKind::kBool) {
        out.SetBool(e.slot, v != 0.0);
      } else {
        out.SetScalar(e.slot, static_cast<float>(v));
      }
    }
  }
  void Reset() {
    for (Entry& e : entries_) e.monitor->Reset();
  }
  const MonitorSchema& schema() const { return *schema_; }
  MonitorValues MakeValues() const { return MonitorValues(*schema_); }

 private:
  struct Entry {
    std::unique_ptr<Monitor<Input>> monitor;
    int slot;
    MonitorKind kind;
  };
  const MonitorSchema* schema_;
  std::vector<Entry> entries_;
};

/// Every monitor as JSON, in id order: name, kind ("bool" | "scalar"), slot, unit, description,
/// reads, and a table-defined monitor's definition (`mbl monitors --json`, recordings' monitors.json, the console's state).
nlohmann::json MonitorsToJson(const MonitorSchema& schema);

}  // namespace mbl
