#pragma once
// Files shipped in worlds/ and robots/ and compiled into the binary (generated at configure time
// from the source tree), so the default scene and the S4Y robot need nothing on disk.
#include <optional>
#include <string_view>
#include <vector>

namespace mbl {

/// Paths of built-in files get this prefix in WorldModel::files, errors and warnings.
inline constexpr std::string_view kBuiltinPrefix = "builtin:";

/// The text of a shipped file by its path in the source tree (e.g. "robots/s4y.robi"), or nothing.
std::optional<std::string_view> BuiltinFile(std::string_view path);
/// The built-in file a "builtin:PATH" name names; nullopt for any other name or an unknown PATH.
std::optional<std::string_view> BuiltinFileNamed(std::string_view name);

/// Every built-in file's path.
std::vector<std::string_view> BuiltinFilePaths();

}  // namespace mbl
