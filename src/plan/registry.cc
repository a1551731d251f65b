#include "plan/registry.h"

#include <stdexcept>

namespace mbl {
namespace {

template <class Type>
const Type* FindByName(const std::vector<Type>& all, std::string_view name) {
  for (const Type& t : all) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

template <class Type>
std::string Names(const std::vector<Type>& all) {
  std::string names;
  for (const Type& t : all) names += (names.empty() ? "" : " | ") + t.name;
  return names;
}

}  // namespace

void Registry::AddVocabulary(VocabularyType vocabulary) {
  if (vocabulary.name.empty()) throw std::logic_error("a vocabulary needs a name");
  if (FindVocabulary(vocabulary.name)) throw std::logic_error("vocabulary '" + vocabulary.name + "' registered twice");
  if (!vocabulary.vocabulary.monitors || !vocabulary.vocabulary.actions) {
    throw std::logic_error("vocabulary '" + vocabulary.name + "' needs a monitor schema and an action set");
  }
  vocabularies_.push_back(std::move(vocabulary));
}

void Registry::AddModule(ModuleType module) {
  if (module.name.empty()) throw std::logic_error("a goal-module type needs a name");
  if (FindModule(module.name)) throw std::logic_error("goal-module '" + module.name + "' registered twice");
  if (!module.make) throw std::logic_error("goal-module '" + module.name + "' has no factory");
  if (!FindVocabulary(module.vocabulary)) {
    throw std::logic_error("goal-module '" + module.name + "' names vocabulary '" + module.vocabulary +
                           "', which is not registered (add it first)");
  }
  modules_.push_back(std::move(module));
}

const VocabularyType* Registry::FindVocabulary(std::string_view name) const { return FindByName(vocabularies_, name); }
const ModuleType* Registry::FindModule(std::string_view name) const { return FindByName(modules_, name); }
std::string Registry::VocabularyNames() const { return Names(vocabularies_); }
std::string Registry::ModuleNames() const { return Names(modules_); }

}  // namespace mbl
