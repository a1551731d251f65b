#pragma once
// Writing a user's file (tables, Q-tables) so that a reader never sees half of it and a failed
// write leaves the old file: the text goes to PATH.tmp, which is then renamed over PATH.
#include <string>
#include <string_view>

namespace mbl {

/// Throws InputError naming `path` and `what` (e.g. "rule table") when it cannot.
void WriteFileAtomically(const std::string& path, std::string_view text, const std::string& what);

}  // namespace mbl
