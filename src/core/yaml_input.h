#pragma once
// Reading YAML input files (navigation configs, noise files, recipes, map files, ROS 2 robot
// profiles): the document, and errors at a node's line and column. Header-only, for the modules
// that link yaml-cpp (core itself does not).
#include <yaml-cpp/yaml.h>

#include <string>

#include "core/error.h"

namespace mbl {

/// An InputError at `mark` (yaml-cpp counts lines and columns from 0, messages from 1).
inline InputError YamlError(const std::string& file, const YAML::Mark& mark, const std::string& message) {
  return InputError({file, mark.line + 1, mark.column + 1}, message);
}

/// The YAML document of `text`; a syntax error is an InputError at its line and column.
inline YAML::Node LoadYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw YamlError(file, e.mark, "invalid YAML: " + e.msg);
  }
}

}  // namespace mbl
