#include "plan/registry.h"

#include <stdexcept>

namespace mbl {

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

const VocabularyType* Registry::FindVocabulary(std::string_view name) const {
  for (const VocabularyType& v : vocabularies_) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

const ModuleType* Registry::FindModule(std::string_view name) const {
  for (const ModuleType& m : modules_) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::string Registry::VocabularyNames() const {
  std::string names;
  for (const VocabularyType& v : vocabularies_) names += (names.empty() ? "" : " | ") + v.name;
  return names;
}

std::string Registry::ModuleNames() const {
  std::string names;
  for (const ModuleType& m : modules_) names += (names.empty() ? "" : " | ") + m.name;
  return names;
}

}  // namespace mbl
