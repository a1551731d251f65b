#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/file.h"
#include "core/rule.h"

namespace mbl {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::optional<double> ParseDouble(std::string_view s) {
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<int> ParseInt(std::string_view s) {
  int v = 0;
  const char* first = s.data();
  if (!s.empty() && s[0] == '+') ++first;
  const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || first == end) return std::nullopt;
  return v;
}

struct Token {
  std::string_view text;
  int column;  // 1-based
};

// Parses one rule from `body` (a line, or a console command without '~').
// `column0` is the column of body[0]. Reports problems into `out` and returns nullopt then.
class RuleParser {
 public:
  RuleParser(const Vocabulary& vocab, const std::string& file, int line, std::vector<Diagnostic>& out)
      : vocab_(vocab), file_(file), line_(line), out_(out) {}

  std::optional<Rule> Parse(std::string_view body, int column0) {
    Rule rule;
    const size_t semi = body.find(';');
    if (semi != std::string_view::npos) {
      std::string_view comment = body.substr(semi + 1);
      while (!comment.empty() && IsBlank(comment.front())) comment.remove_prefix(1);
      while (!comment.empty() && IsBlank(comment.back())) comment.remove_suffix(1);
      rule.comment = std::string(comment);
      body = body.substr(0, semi);
    }
    std::vector<Token> tokens;
    for (size_t i = 0; i < body.size();) {
      if (IsBlank(body[i])) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j < body.size() && !IsBlank(body[j])) ++j;
      tokens.push_back({body.substr(i, j - i), column0 + static_cast<int>(i)});
      i = j;
    }
    const size_t errors_before = out_.size();
    if (tokens.size() < 3) {
      Error(column0 + static_cast<int>(body.size()), "expected ACTION LEVEL WEIGHT [SUPPORT...] [; comment], got " +
                                                         std::to_string(tokens.size()) +
                                                         (tokens.size() == 1 ? " field" : " fields"));
      return std::nullopt;
    }
    rule.action = std::string(tokens[0].text);
    if (!vocab_.actions->Find(rule.action)) {
      Error(tokens[0].column, "unknown action '" + rule.action + "' (see `mbl actions`)");
    }
    if (const auto level = ParseInt(tokens[1].text)) {
      rule.level = *level;
    } else {
      Error(tokens[1].column, "expected an integer level, got '" + std::string(tokens[1].text) + "'");
    }
    ParseWeight(tokens[2], rule.weight);
    for (size_t i = 3; i < tokens.size(); ++i) ParseSupport(tokens[i], rule.support);
    if (out_.size() != errors_before) return std::nullopt;
    return rule;
  }

 private:
  void Error(int column, std::string message) { out_.push_back({{file_, line_, column}, std::move(message)}); }

  void ParseWeight(const Token& token, Weight& weight) {
    std::string_view t = token.text;
    if (t[0] != '=') {
      const auto w = ParseDouble(t);
      if (!w || *w < 0 || *w > kMaxWeight) {
        Error(token.column, "expected a weight (a number 0.." + std::to_string(static_cast<long long>(kMaxWeight)) +
                                ", or =SCALAR:w@v,...), got '" + std::string(t) + "'");
      } else {
        weight.constant = *w;
      }
      return;
    }
    const size_t colon = t.find(':');
    if (colon == std::string_view::npos) {
      Error(token.column, "expected ':' after the scalar monitor in weight function '" + std::string(t) + "'");
      return;
    }
    weight.scalar = std::string(t.substr(1, colon - 1));
    const auto id = vocab_.monitors->Find(weight.scalar);
    if (weight.scalar.empty()) {
      Error(token.column + 1, "expected a scalar monitor name after '='");
    } else if (!id) {
      Error(token.column + 1, "unknown monitor '" + weight.scalar + "' (see `mbl monitors`)");
    } else if (vocab_.monitors->info(*id).kind != MonitorKind::kScalar) {
      Error(token.column + 1, "'" + weight.scalar + "' is a boolean monitor; a weight function needs a scalar monitor");
    }
    size_t pos = colon + 1;
    if (pos >= t.size()) {
      Error(token.column + static_cast<int>(pos), "expected w@v points after ':'");
      return;
    }
    while (pos <= t.size()) {
      size_t end = t.find(',', pos);
      if (end == std::string_view::npos) end = t.size();
      const std::string_view point = t.substr(pos, end - pos);
      const int column = token.column + static_cast<int>(pos);
      const size_t at = point.find('@');
      const auto w = at == std::string_view::npos ? std::nullopt : ParseDouble(point.substr(0, at));
      const auto v = at == std::string_view::npos ? std::nullopt : ParseDouble(point.substr(at + 1));
      if (!w || !v) {
        Error(column, "expected a point w@v (two numbers), got '" + std::string(point) + "'");
      } else if (*w < 0 || *w > kMaxWeight) {
        Error(column, "expected a weight 0.." + std::to_string(static_cast<long long>(kMaxWeight)) + " in point '" +
                          std::string(point) + "'");
      } else if (!weight.points.empty() && *v <= weight.points.back().value) {
        Error(column, "expected values strictly increasing: " + FormatNumber(*v) + " after " +
                          FormatNumber(weight.points.back().value));
      } else {
        weight.points.push_back({*w, *v});
      }
      pos = end + 1;
    }
  }

  void ParseSupport(const Token& token, std::vector<SupportTerm>& support) {
    SupportTerm term;
    std::string_view name = token.text;
    int column = token.column;
    if (name[0] == '!') {
      term.required = false;
      name.remove_prefix(1);
      ++column;
    }
    term.monitor = std::string(name);
    const auto id = vocab_.monitors->Find(name);
    if (name.empty()) {
      Error(column, "expected a monitor name after '!'");
      return;
    }
    if (!id) {
      Error(column, "unknown monitor '" + term.monitor + "' (see `mbl monitors`)");
      return;
    }
    if (vocab_.monitors->info(*id).kind != MonitorKind::kBool) {
      Error(column, "'" + term.monitor + "' is a scalar monitor; a support needs boolean monitors");
      return;
    }
    for (const SupportTerm& other : support) {
      if (other.monitor == term.monitor) {
        Error(column, "monitor '" + term.monitor + "' appears twice in the support");
        return;
      }
    }
    support.push_back(std::move(term));
  }

  const Vocabulary& vocab_;
  const std::string& file_;
  int line_;
  std::vector<Diagnostic>& out_;
};

bool IsCommentOrBlank(std::string_view line) {
  size_t i = 0;
  while (i < line.size() && IsBlank(line[i])) ++i;
  return i == line.size() || line[i] == '#';
}

std::string JoinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += FormatLocated(d.where, d.message);
  }
  return text;
}

}  // namespace

double Weight::At(double x) const { return is_function() ? PiecewiseLinear(points, x) : constant; }

std::string FormatNumber(double value) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, value);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(value);
}

std::string FormatWeight(const Weight& weight) {
  if (!weight.is_function()) return FormatNumber(weight.constant);
  std::string text = "=" + weight.scalar + ":";
  for (size_t i = 0; i < weight.points.size(); ++i) {
    if (i) text += ',';
    text += FormatNumber(weight.points[i].weight) + "@" + FormatNumber(weight.points[i].value);
  }
  return text;
}

std::string FormatRule(const Rule& rule) {
  std::string text = rule.action + " " + std::to_string(rule.level) + " " + FormatWeight(rule.weight);
  for (const SupportTerm& term : rule.support) text += (term.required ? " " : " !") + term.monitor;
  if (!rule.comment.empty()) text += " ; " + rule.comment;
  return text;
}

TableError::TableError(std::vector<Diagnostic> diagnostics)
    : InputError(diagnostics.empty() ? SourceLocation{} : diagnostics.front().where,
                 diagnostics.empty() ? "invalid table" : diagnostics.front().message),
      diagnostics_(std::move(diagnostics)),
      text_(JoinDiagnostics(diagnostics_)) {}

RuleTable RuleTable::Parse(std::string_view text, const std::string& filename, const Vocabulary& vocab) {
  RuleTable table;
  table.filename_ = filename;
  table.vocab_ = vocab;
  std::vector<Diagnostic> errors;
  const bool empty = text.empty();
  table.final_newline_ = !empty && text.back() == '\n';
  if (table.final_newline_) text.remove_suffix(1);
  // Monitor definitions first: rules may use monitors defined further down.
  std::vector<int> rule_lines;  // 0-based indices of the lines to parse as rules
  int line_number = 0;
  for (size_t pos = 0; !empty;) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    ++line_number;
    if (line.find('\0') != std::string_view::npos) {
      errors.push_back({{filename, line_number, static_cast<int>(line.find('\0')) + 1},
                        "unexpected NUL byte; a table is a text file"});
    } else if (TableMonitorSet::IsDefinition(line)) {
      table.monitors_.ParseLine(line, filename, line_number, errors);
    } else if (!IsCommentOrBlank(line)) {
      rule_lines.push_back(line_number - 1);
    }
    table.lines_.push_back({std::string(line), std::nullopt});
    if (end == text.size()) break;
    pos = end + 1;
  }
  if (!table.monitors_.empty()) {
    table.schema_ = table.monitors_.Resolve(*vocab.monitors, errors);
    table.vocab_.monitors = table.schema_.get();
  }
  for (const int i : rule_lines) {
    Line& entry = table.lines_[i];
    entry.rule = RuleParser(table.vocab_, filename, i + 1, errors).Parse(entry.text, 1);
  }
  std::stable_sort(errors.begin(), errors.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.where.line != b.where.line ? a.where.line < b.where.line : a.where.column < b.where.column;
  });
  if (!errors.empty()) throw TableError(std::move(errors));
  table.Reindex();
  return table;
}

RuleTable RuleTable::Load(const std::string& path, const Vocabulary& vocab) {
  return Parse(ReadInputFile(path, "rule table"), path, vocab);
}

Rule RuleTable::ParseCommand(std::string_view command, std::vector<SupportTerm> support, const Vocabulary& vocab) {
  int column = 1;
  while (!command.empty() && IsBlank(command.front())) {
    command.remove_prefix(1);
    ++column;
  }
  if (!command.empty() && command.front() == '~') {
    command.remove_prefix(1);
    ++column;
  }
  std::vector<Diagnostic> errors;
  const std::string where = "<command>";
  auto rule = RuleParser(vocab, where, 1, errors).Parse(command, column);
  if (rule && rule->support.size() > 0) {
    errors.push_back(
        {{where, 1, column}, "expected ~ACTION LEVEL WEIGHT; comment (the support comes from the selected monitors)"});
  }
  if (!errors.empty()) throw TableError(std::move(errors));
  rule->support = std::move(support);
  RuleTable probe;
  probe.vocab_ = vocab;
  probe.Validate(*rule);
  return *rule;
}

std::string RuleTable::Save() const {
  std::string out;
  for (size_t i = 0; i < lines_.size(); ++i) {
    out += lines_[i].text;
    if (i + 1 < lines_.size() || final_newline_) out += '\n';
  }
  return out;
}

void RuleTable::SaveTo(const std::string& path) const { WriteFileAtomically(path, Save(), "rule table"); }

void RuleTable::Reindex() {
  rule_lines_.clear();
  for (size_t i = 0; i < lines_.size(); ++i) {
    if (lines_[i].rule) rule_lines_.push_back(static_cast<int>(i));
  }
}

void RuleTable::Validate(const Rule& rule) const {
  // One checker for files and edits: a rule is valid when its canonical text parses back to it.
  std::vector<Diagnostic> errors;
  const std::string where = "<edit>";
  if (rule.comment.find_first_of("\n\r") != std::string::npos) {
    errors.push_back({{where, 1, 0}, "a comment must be a single line"});
  } else {
    const std::string text = FormatRule(rule);
    const auto parsed = RuleParser(vocab_, where, 1, errors).Parse(text, 1);
    if (parsed && !(*parsed == rule) && errors.empty()) {
      errors.push_back({{where, 1, 0}, "rule does not survive a save: '" + text + "'"});
    }
  }
  if (!errors.empty()) throw TableError(std::move(errors));
}

int RuleTable::Add(const Rule& rule) {
  Validate(rule);
  lines_.push_back({FormatRule(rule), rule});
  Reindex();
  return size() - 1;
}

void RuleTable::Remove(int index) {
  lines_.erase(lines_.begin() + rule_lines_.at(index));
  Reindex();
}

void RuleTable::SetLevelAndWeight(int index, int level, const Weight& weight) {
  Line& line = lines_[rule_lines_.at(index)];
  Rule edited = *line.rule;
  edited.level = level;
  edited.weight = weight;
  Validate(edited);
  line.rule = edited;
  line.text = FormatRule(edited);
}

int RuleTable::Move(int index, int delta) {
  const int from = rule_lines_.at(index);
  const int to = from + (delta < 0 ? -1 : 1);
  if (to < 0 || to >= static_cast<int>(lines_.size())) return index;
  std::swap(lines_[from], lines_[to]);
  Reindex();
  for (int i = 0; i < size(); ++i) {
    if (rule_lines_[i] == to) return i;
  }
  return index;
}

}  // namespace mbl
