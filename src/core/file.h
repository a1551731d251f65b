#pragma once
// Reading and writing a user's files. Every text input (tables, configs, recipes, scenes, robot
// files, Q-tables) is read by ReadInputFile, so each gets the same checks: a regular file (not a
// directory or a device), at most kMaxInputFileBytes, valid UTF-8 (names and text end up in JSON
// output, which must be UTF-8). Writing goes to PATH.tmp, then a rename over PATH, so a reader
// never sees half a file and a failed write leaves the old one.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/error.h"

namespace mbl {

/// The largest input text file MBL reads (a 16 x 16 maze is 2 KB, the shipped Q-table 100 KB).
inline constexpr size_t kMaxInputFileBytes = size_t{64} << 20;

/// The 1-based line and column of the first byte that is not part of valid UTF-8, if any.
std::optional<SourceLocation> FindInvalidUtf8(std::string_view text);

/// `text` with every byte that is not part of valid UTF-8 written as \xNN: messages that quote
/// a piece of input (cut anywhere) stay valid UTF-8, as JSON output needs.
std::string EscapeInvalidUtf8(std::string_view text);

/// A file's whole text. Throws InputError at `where` (or naming `path` when `where` has no file)
/// when it is missing or not a regular file, too large, or not valid UTF-8 (with its line and
/// column); `what` names the kind of file in the message, e.g. "rule table".
std::string ReadInputFile(const std::string& path, const std::string& what = "file", const SourceLocation& where = {});

/// The same checks but UTF-8's, for binary inputs (a map's PGM image).
std::string ReadInputBytes(const std::string& path, const std::string& what = "file", const SourceLocation& where = {});

/// Throws InputError naming `path` and `what` (e.g. "rule table") when it cannot.
void WriteFileAtomically(const std::string& path, std::string_view text, const std::string& what);

}  // namespace mbl
