#pragma once
// InputError: bad input (a file, a command-line value) with the place it came from.
// Every loader throws it; the command line prints what() and exits with code 2.
#include <stdexcept>
#include <string>

namespace mbl {

struct SourceLocation {
  std::string file;  ///< file name as given, or "<command line>" etc.
  int line = 0;      ///< 1-based, 0 when unknown
  int column = 0;    ///< 1-based, 0 when unknown
};

/// One problem found in a file, with its place (a table reports all of them at once).
struct Diagnostic {
  SourceLocation where;
  std::string message;
};

/// Formats "file:line:column: message" (omitting unknown parts).
std::string FormatLocated(const SourceLocation& where, const std::string& message);

class InputError : public std::runtime_error {
 public:
  InputError(SourceLocation where, const std::string& message)
      : std::runtime_error(FormatLocated(where, message)), where_(std::move(where)), message_(message) {}
  const SourceLocation& where() const { return where_; }
  /// The message without the location.
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

}  // namespace mbl
