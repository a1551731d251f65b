#include "robot/text_scan.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/file.h"

namespace mbl {

std::vector<TextLine> SplitLines(std::string_view text) {
  std::vector<TextLine> lines;
  size_t start = 0;
  int number = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\n' && text[i] != '\r') continue;
    lines.push_back({text.substr(start, i - start), number++});
    if (text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    start = i + 1;
  }
  if (start < text.size()) lines.push_back({text.substr(start), number});
  return lines;
}

std::vector<Token> SplitTokens(std::string_view line, std::string_view comment_chars) {
  if (const size_t comment = line.find_first_of(comment_chars); comment != std::string_view::npos) {
    line = line.substr(0, comment);
  }
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ' || line[i] == '\t') {
      ++i;
      continue;
    }
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return tokens;
}

bool TryParseNumber(std::string_view text, double& value) {
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  const size_t sign = !plus && !text.empty() && text.front() == '-' ? 1 : 0;
  // from_chars would accept "inf" and "nan"; they are never meaningful in these files.
  if (sign >= text.size() || !(std::isdigit(static_cast<unsigned char>(text[sign])) || text[sign] == '.')) {
    return false;
  }
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

double ParseNumber(const std::string& file, int line, const Token& token, std::string_view what) {
  double value = 0;
  if (!TryParseNumber(token.text, value)) {
    throw InputError({file, line, token.column},
                     "expected " + std::string(what) + " (a number), got '" + std::string(token.text) + "'");
  }
  return value;
}

int ParseInt(const std::string& file, int line, const Token& token, std::string_view what) {
  const double value = ParseNumber(file, line, token, what);
  if (value != std::floor(value) || std::fabs(value) > 1e9) {
    throw InputError({file, line, token.column},
                     "expected " + std::string(what) + " (an integer), got '" + std::string(token.text) + "'");
  }
  return static_cast<int>(value);
}

std::string ReadTextFile(const std::string& path, const SourceLocation& where) {
  return ReadInputFile(path, "file", where);
}

}  // namespace mbl
