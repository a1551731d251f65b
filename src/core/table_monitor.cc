#include "core/table_monitor.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <unordered_map>

namespace mbl {
namespace {

using Code = MonitorOp::Code;
using Node = TableMonitorSet::Node;

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool IsIdentStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool IsIdentChar(char c) { return IsIdentStart(c) || (c >= '0' && c <= '9'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// Deeper nesting than this is surely not a monitor anyone writes; the bound keeps the recursive
// parser's stack small whatever the input.
constexpr int kMaxNesting = 50;

struct Token {
  enum class Kind : uint8_t { kEnd, kNumber, kName, kOp } kind = Kind::kEnd;
  std::string_view text;
  int column = 0;  // 1-based, in the line
  double number = 0;
};

// Recursive descent over one definition's expression; nodes go into `nodes`.
class ExpressionParser {
 public:
  ExpressionParser(std::string_view line, size_t from, size_t to, const std::string& file, int line_number,
                   std::vector<Node>& nodes, std::vector<Diagnostic>& errors)
      : line_(line), pos_(from), end_(to), file_(file), line_number_(line_number), nodes_(nodes), errors_(errors) {
    Next();
  }

  // EXPRESSION [for DURATION]; returns the root, or -1 after reporting an error.
  int Parse(double& hold, std::string& hold_text, size_t& expression_end) {
    const int root = Or();
    if (failed_) return -1;
    expression_end = token_.kind == Token::Kind::kEnd ? end_ : static_cast<size_t>(token_.column - 1);
    if (token_.kind == Token::Kind::kName && token_.text == "for") {
      Next();
      const Token amount = token_;
      if (amount.kind != Token::Kind::kNumber) {
        return Fail(amount.column, "expected a duration after 'for', e.g. 2s or 500ms");
      }
      Next();
      double unit = 0;
      if (token_.kind == Token::Kind::kName && token_.text == "s") unit = 1;
      if (token_.kind == Token::Kind::kName && token_.text == "ms") unit = 1e-3;
      const int unit_column = amount.column + static_cast<int>(amount.text.size());
      if (unit == 0 || token_.column != unit_column) {
        return Fail(amount.column, "expected a duration with its unit, e.g. 2s or 500ms");
      }
      hold = amount.number * unit;
      if (!(hold > 0 && hold <= 3600)) return Fail(amount.column, "expected a duration above 0 and at most 3600 s");
      hold_text = std::string(amount.text) + std::string(token_.text);
      Next();
    }
    if (token_.kind != Token::Kind::kEnd) {
      return Fail(token_.column, "unexpected '" + std::string(token_.text) + "' after the expression");
    }
    return root;
  }

 private:
  int Fail(int column, std::string message) {
    if (!failed_) errors_.push_back({{file_, line_number_, column}, std::move(message)});
    failed_ = true;
    return -1;
  }

  void Next() {
    while (pos_ < end_ && IsBlank(line_[pos_])) ++pos_;
    token_ = Token{};
    token_.column = static_cast<int>(pos_) + 1;
    if (pos_ >= end_) return;
    const char c = line_[pos_];
    const size_t start = pos_;
    if (IsDigit(c) || (c == '.' && pos_ + 1 < end_ && IsDigit(line_[pos_ + 1]))) {
      while (pos_ < end_ && (IsDigit(line_[pos_]) || line_[pos_] == '.')) ++pos_;
      if (pos_ < end_ && (line_[pos_] == 'e' || line_[pos_] == 'E')) {
        size_t p = pos_ + 1;
        if (p < end_ && (line_[p] == '+' || line_[p] == '-')) ++p;
        if (p < end_ && IsDigit(line_[p])) {
          while (p < end_ && IsDigit(line_[p])) ++p;
          pos_ = p;
        }
      }
      token_.kind = Token::Kind::kNumber;
      token_.text = line_.substr(start, pos_ - start);
      const auto [ptr, ec] =
          std::from_chars(token_.text.data(), token_.text.data() + token_.text.size(), token_.number);
      if (ec != std::errc() || ptr != token_.text.data() + token_.text.size() || !std::isfinite(token_.number)) {
        Fail(token_.column, "expected a finite number, got '" + std::string(token_.text) + "'");
      }
      return;
    }
    if (IsIdentStart(c)) {
      while (pos_ < end_ && IsIdentChar(line_[pos_])) ++pos_;
      token_.kind = Token::Kind::kName;
      token_.text = line_.substr(start, pos_ - start);
      return;
    }
    static constexpr std::string_view kTwo[] = {"<=", ">=", "==", "!="};
    for (std::string_view op : kTwo) {
      if (line_.substr(pos_, 2) == op && pos_ + 2 <= end_) {
        pos_ += 2;
        token_.kind = Token::Kind::kOp;
        token_.text = op;
        return;
      }
    }
    if (std::string_view("()&|!<>+-*/,").find(c) != std::string_view::npos) {
      ++pos_;
      token_.kind = Token::Kind::kOp;
      token_.text = line_.substr(start, 1);
      return;
    }
    token_.kind = Token::Kind::kOp;
    token_.text = line_.substr(start, 1);
    Fail(token_.column, c == '=' ? "expected '==' to compare (a single '=' only follows the name)"
                                 : "unexpected character '" + std::string(1, c) + "' in the expression");
  }

  bool IsOp(std::string_view op) const { return token_.kind == Token::Kind::kOp && token_.text == op; }

  int Add(Node node) {
    node.start = node.kind == Node::Kind::kBinary && node.op != Code::kMin && node.op != Code::kMax
                     ? nodes_[node.a].start
                     : node.column;
    nodes_.push_back(std::move(node));
    return static_cast<int>(nodes_.size()) - 1;
  }
  int Binary(Code code, std::string_view text, int column, int a, int b) {
    if (a < 0 || b < 0) return -1;
    return Add({Node::Kind::kBinary, code, 0, std::string(text), column, a, b});
  }

  int Or() {
    int left = And();
    while (!failed_ && IsOp("|")) {
      const int column = token_.column;
      Next();
      left = Binary(Code::kOr, "|", column, left, And());
    }
    return left;
  }
  int And() {
    int left = Not();
    while (!failed_ && IsOp("&")) {
      const int column = token_.column;
      Next();
      left = Binary(Code::kAnd, "&", column, left, Not());
    }
    return left;
  }
  int Not() {
    if (IsOp("!")) {
      const int column = token_.column;
      if (++depth_ > kMaxNesting) return Fail(column, "expression nested too deeply");
      Next();
      const int a = Not();
      --depth_;
      return a < 0 ? -1 : Add({Node::Kind::kUnary, Code::kNot, 0, "!", column, a, -1});
    }
    return Comparison();
  }
  int Comparison() {
    const int left = Sum();
    static constexpr std::pair<std::string_view, Code> kOps[] = {
        {"<", Code::kLt}, {"<=", Code::kLe}, {">", Code::kGt}, {">=", Code::kGe}, {"==", Code::kEq}, {"!=", Code::kNe}};
    for (const auto& [text, code] : kOps) {
      if (!failed_ && IsOp(text)) {
        const int column = token_.column;
        Next();
        const int result = Binary(code, text, column, left, Sum());
        for (const auto& [again, unused] : kOps) {
          if (!failed_ && IsOp(again)) return Fail(token_.column, "comparisons do not chain; combine them with '&'");
        }
        return result;
      }
    }
    return left;
  }
  int Sum() {
    int left = Product();
    while (!failed_ && (IsOp("+") || IsOp("-"))) {
      const Code code = IsOp("+") ? Code::kAdd : Code::kSub;
      const std::string_view text = token_.text;
      const int column = token_.column;
      Next();
      left = Binary(code, text, column, left, Product());
    }
    return left;
  }
  int Product() {
    int left = Unary();
    while (!failed_ && (IsOp("*") || IsOp("/"))) {
      const Code code = IsOp("*") ? Code::kMul : Code::kDiv;
      const std::string_view text = token_.text;
      const int column = token_.column;
      Next();
      left = Binary(code, text, column, left, Unary());
    }
    return left;
  }
  int Unary() {
    if (IsOp("-")) {
      const int column = token_.column;
      if (++depth_ > kMaxNesting) return Fail(column, "expression nested too deeply");
      Next();
      const int a = Unary();
      --depth_;
      return a < 0 ? -1 : Add({Node::Kind::kUnary, Code::kNeg, 0, "-", column, a, -1});
    }
    return Primary();
  }
  int Primary() {
    if (failed_) return -1;
    const Token t = token_;
    if (t.kind == Token::Kind::kNumber) {
      Next();
      return Add({Node::Kind::kNumber, Code::kNumber, t.number, std::string(t.text), t.column, -1, -1});
    }
    if (IsOp("(")) {
      if (++depth_ > kMaxNesting) return Fail(t.column, "expression nested too deeply");
      Next();
      const int inner = Or();
      --depth_;
      if (failed_) return -1;
      if (!IsOp(")")) return Fail(token_.column, "expected ')' to close the '(' at column " + std::to_string(t.column));
      Next();
      nodes_[inner].start = t.column;
      return inner;
    }
    if (t.kind == Token::Kind::kName) {
      Next();
      if (IsOp("(")) return Call(t);
      if (t.text == "for") return Fail(t.column, "expected an expression before 'for'");
      return Add({Node::Kind::kName, Code::kNumber, 0, std::string(t.text), t.column, -1, -1});
    }
    if (t.kind == Token::Kind::kEnd) return Fail(t.column, "expected a number, a monitor name or '(' here");
    return Fail(t.column, "expected a number, a monitor name or '(', got '" + std::string(t.text) + "'");
  }
  int Call(const Token& function) {
    const bool unary = function.text == "abs";
    const bool binary = function.text == "min" || function.text == "max";
    if (!unary && !binary) {
      return Fail(function.column, "unknown function '" + std::string(function.text) + "' (abs, min, max)");
    }
    if (++depth_ > kMaxNesting) return Fail(function.column, "expression nested too deeply");
    Next();  // '('
    const int a = Or();
    int b = -1;
    if (binary && !failed_) {
      if (!IsOp(",")) return Fail(token_.column, "expected ',' and a second argument of " + std::string(function.text));
      Next();
      b = Or();
    }
    --depth_;
    if (failed_) return -1;
    if (!IsOp(")")) return Fail(token_.column, "expected ')' after the argument" + std::string(binary ? "s" : ""));
    Next();
    if (unary) return Add({Node::Kind::kUnary, Code::kAbs, 0, "abs", function.column, a, -1});
    return Binary(function.text == "min" ? Code::kMin : Code::kMax, function.text, function.column, a, b);
  }

  std::string_view line_;
  size_t pos_, end_;
  const std::string& file_;
  int line_number_;
  std::vector<Node>& nodes_;
  std::vector<Diagnostic>& errors_;
  Token token_;
  bool failed_ = false;
  int depth_ = 0;
};

enum class Type : uint8_t { kBool, kScalar, kError };

// & | ! take booleans; every other operator scalars.
bool TakesBooleans(Code op) { return op == Code::kNot || op == Code::kAnd || op == Code::kOr; }
// Logic and comparisons make booleans; arithmetic scalars.
bool MakesBoolean(Code op) { return TakesBooleans(op) || (op >= Code::kLt && op <= Code::kNe); }

const char* TypeName(Type t) { return t == Type::kBool ? "a boolean" : "a scalar"; }

}  // namespace

bool TableMonitorSet::IsDefinition(std::string_view line) {
  size_t i = 0;
  while (i < line.size() && IsBlank(line[i])) ++i;
  return line.substr(i, 7) == "monitor" && (i + 7 == line.size() || IsBlank(line[i + 7]));
}

void TableMonitorSet::ParseLine(std::string_view line, const std::string& file, int line_number,
                                std::vector<Diagnostic>& errors) {
  auto error = [&](size_t index, std::string message) {
    errors.push_back({{file, line_number, static_cast<int>(index) + 1}, std::move(message)});
  };
  if (static_cast<int>(monitors_.size()) >= kMaxTableMonitors) {
    return error(0, "more than " + std::to_string(kMaxTableMonitors) + " monitor definitions in one table");
  }
  TableMonitor m;
  size_t end = line.find(';');
  if (end != std::string_view::npos) {
    std::string_view comment = line.substr(end + 1);
    while (!comment.empty() && IsBlank(comment.front())) comment.remove_prefix(1);
    while (!comment.empty() && IsBlank(comment.back())) comment.remove_suffix(1);
    m.comment = std::string(comment);
  } else {
    end = line.size();
  }
  size_t i = line.find("monitor") + 7;
  while (i < end && IsBlank(line[i])) ++i;
  const size_t name_start = i;
  while (i < end && IsIdentChar(line[i])) ++i;
  m.name = std::string(line.substr(name_start, i - name_start));
  m.where = {file, line_number, static_cast<int>(name_start) + 1};
  const bool capitals = !m.name.empty() && m.name[0] >= 'A' && m.name[0] <= 'Z' &&
                        std::all_of(m.name.begin(), m.name.end(), [](char c) { return !(c >= 'a' && c <= 'z'); });
  if (!capitals) {
    return error(name_start, "expected monitor NAME = EXPRESSION, the name in capitals (A-Z, 0-9, _)");
  }
  while (i < end && IsBlank(line[i])) ++i;
  if (i >= end || line[i] != '=' || (i + 1 < end && line[i + 1] == '=')) {
    return error(i, "expected '=' after the monitor's name");
  }
  ++i;
  while (i < end && IsBlank(line[i])) ++i;
  if (end - i > kMaxMonitorExpression) {
    return error(i, "expression longer than " + std::to_string(kMaxMonitorExpression) + " characters");
  }
  if (i >= end) return error(i, "expected an expression after '='");
  size_t expression_end = end;
  const int root =
      ExpressionParser(line, i, end, file, line_number, nodes_, errors).Parse(m.hold, m.hold_text, expression_end);
  if (root < 0) return;
  std::string_view expression = line.substr(i, expression_end - i);
  while (!expression.empty() && IsBlank(expression.back())) expression.remove_suffix(1);
  m.expression = std::string(expression);
  monitors_.push_back(std::move(m));
  roots_.push_back(root);
}

std::shared_ptr<const MonitorSchema> TableMonitorSet::Resolve(const MonitorSchema& base,
                                                              std::vector<Diagnostic>& errors) {
  const size_t errors_before = errors.size();
  auto error = [&](const TableMonitor& m, int column, std::string message) {
    errors.push_back({{m.where.file, m.where.line, column}, std::move(message)});
  };
  std::unordered_map<std::string, int> by_name;
  std::vector<bool> usable(monitors_.size(), true);
  for (size_t i = 0; i < monitors_.size(); ++i) {
    const TableMonitor& m = monitors_[i];
    if (base.Find(m.name)) {
      error(m, m.where.column, "'" + m.name + "' is already a built-in monitor (see `mbl monitors`)");
      usable[i] = false;
    } else if (const auto [it, added] = by_name.emplace(m.name, static_cast<int>(i)); !added) {
      error(m, m.where.column,
            "monitor '" + m.name + "' is already defined on line " + std::to_string(monitors_[it->second].where.line));
      usable[i] = false;
    }
  }

  // Types, depth first through the definitions a definition names; a cycle is reported once, at
  // the definition where it closes, and its monitors type as errors (no cascade of messages).
  enum class Mark : uint8_t { kNew, kActive, kDone };
  std::vector<Mark> mark(monitors_.size(), Mark::kNew);
  std::vector<Type> type(monitors_.size(), Type::kError);
  std::vector<int> stack;
  std::function<Type(int, int)> type_of_node;
  std::function<Type(int)> type_of_monitor = [&](int i) -> Type {
    if (mark[i] == Mark::kDone) return type[i];
    if (mark[i] == Mark::kActive) {
      std::string cycle;
      for (auto it = std::find(stack.begin(), stack.end(), i); it != stack.end(); ++it) {
        cycle += monitors_[*it].name + " -> ";
      }
      error(monitors_[stack.back()], monitors_[stack.back()].where.column,
            "monitor dependency cycle: " + cycle + monitors_[i].name);
      for (auto it = std::find(stack.begin(), stack.end(), i); it != stack.end(); ++it) usable[*it] = false;
      return Type::kError;
    }
    mark[i] = Mark::kActive;
    stack.push_back(i);
    Type t = type_of_node(i, roots_[i]);
    const TableMonitor& m = monitors_[i];
    if (t == Type::kScalar && m.hold > 0) {
      error(m, m.where.column,
            "'for " + m.hold_text + "' needs a boolean expression; '" + m.expression + "' is a scalar");
      t = Type::kError;
    }
    stack.pop_back();
    mark[i] = Mark::kDone;
    if (!usable[i]) t = Type::kError;
    type[i] = t;
    return t;
  };
  auto describe = [&](int n, Type t) {
    return nodes_[n].kind == Node::Kind::kName ? "'" + nodes_[n].name + "' is " + TypeName(t) + " monitor"
                                               : std::string("it is ") + TypeName(t);
  };
  type_of_node = [&](int m, int n) -> Type {
    const Node& node = nodes_[n];
    switch (node.kind) {
      case Node::Kind::kNumber: return Type::kScalar;
      case Node::Kind::kName: {
        if (std::find(monitors_[m].reads.begin(), monitors_[m].reads.end(), node.name) == monitors_[m].reads.end()) {
          monitors_[m].reads.push_back(node.name);
        }
        if (const auto id = base.Find(node.name)) {
          return base.info(*id).kind == MonitorKind::kBool ? Type::kBool : Type::kScalar;
        }
        if (const auto it = by_name.find(node.name); it != by_name.end()) {
          const Type t = type_of_monitor(it->second);
          if (t == Type::kError) usable[m] = false;
          return t;
        }
        error(monitors_[m], node.column, "unknown monitor '" + node.name + "' (see `mbl monitors`)");
        return Type::kError;
      }
      case Node::Kind::kUnary:
      case Node::Kind::kBinary: {
        const Type want = TakesBooleans(node.op) ? Type::kBool : Type::kScalar;
        Type result = MakesBoolean(node.op) ? Type::kBool : Type::kScalar;
        for (const int operand : {node.a, node.b}) {
          if (operand < 0) continue;
          const Type t = type_of_node(m, operand);
          if (t == Type::kError) {
            result = Type::kError;
          } else if (t != want) {
            error(monitors_[m], nodes_[operand].start,
                  "'" + node.name + "' needs " + TypeName(want) +
                      (node.kind == Node::Kind::kUnary ? "" : " on each side") + "; " + describe(operand, t));
            result = Type::kError;
          }
        }
        return result;
      }
    }
    return Type::kError;
  };
  for (int i = 0; i < size(); ++i) type_of_monitor(i);

  // Every definition goes into the schema, erroneous ones too (with the kind their outermost
  // operator says), so that rules using them get no second message.
  std::function<MonitorKind(int)> intended = [&](int n) {
    const Node& node = nodes_[n];
    if (node.kind == Node::Kind::kName) {
      if (const auto id = base.Find(node.name)) return base.info(*id).kind;
      return MonitorKind::kBool;  // (a table monitor, unknown or in error; its own message says so)
    }
    return MakesBoolean(node.op) ? MonitorKind::kBool : MonitorKind::kScalar;
  };
  auto schema = std::make_shared<MonitorSchema>(base);
  for (size_t i = 0; i < monitors_.size(); ++i) {
    TableMonitor& m = monitors_[i];
    if (base.Find(m.name) || schema->Find(m.name)) continue;
    m.kind = type[i] == Type::kError ? intended(roots_[i])
                                     : (type[i] == Type::kBool ? MonitorKind::kBool : MonitorKind::kScalar);
    MonitorInfo info;
    info.name = m.name;
    info.kind = m.kind;
    info.description = m.comment.empty() ? m.Definition() : m.comment;
    info.reads = m.reads;
    info.definition = m.Definition();
    m.slot = schema->slot(schema->Add(std::move(info)));
  }
  if (errors.size() != errors_before) return schema;

  // Compile to postfix. Every name is known and typed by now.
  for (size_t i = 0; i < monitors_.size(); ++i) {
    TableMonitor& m = monitors_[i];
    int depth = 0;
    std::function<void(int)> emit = [&](int n) {
      const Node& node = nodes_[n];
      if (node.a >= 0) emit(node.a);
      if (node.b >= 0) emit(node.b);
      MonitorOp op{node.op, 0, node.value};
      if (node.kind == Node::Kind::kName) {
        const int id = *schema->Find(node.name);
        op.code = schema->info(id).kind == MonitorKind::kBool ? Code::kBool : Code::kScalar;
        op.slot = schema->slot(id);
      }
      depth += node.kind == Node::Kind::kBinary ? -1 : (node.kind == Node::Kind::kUnary ? 0 : 1);
      m.stack = std::max(m.stack, depth);
      m.program.push_back(op);
    };
    emit(roots_[i]);
  }
  // Evaluation order among the table's monitors (built-in ones are all evaluated before).
  std::vector<bool> placed(monitors_.size(), false);
  std::function<void(int)> place = [&](int i) {
    if (placed[i]) return;
    placed[i] = true;
    for (const std::string& name : monitors_[i].reads) {
      if (const auto it = by_name.find(name); it != by_name.end()) place(it->second);
    }
    order_.push_back(i);
  };
  for (int i = 0; i < size(); ++i) place(i);
  nodes_.clear();
  roots_.clear();
  return schema;
}

namespace {

// A binary operator's value. Every comparison with NaN is false, != included (IEEE would make it
// true); min/max with an unknown (NaN) value is unknown (a NaN sum).
double Apply(Code op, double a, double b) {
  switch (op) {
    case Code::kAdd: return a + b;
    case Code::kSub: return a - b;
    case Code::kMul: return a * b;
    case Code::kDiv: return a / b;
    case Code::kMin: return a != a || b != b ? a + b : std::min(a, b);
    case Code::kMax: return a != a || b != b ? a + b : std::max(a, b);
    case Code::kLt: return a < b ? 1.0 : 0.0;
    case Code::kLe: return a <= b ? 1.0 : 0.0;
    case Code::kGt: return a > b ? 1.0 : 0.0;
    case Code::kGe: return a >= b ? 1.0 : 0.0;
    case Code::kEq: return a == b ? 1.0 : 0.0;
    case Code::kNe: return a < b || a > b ? 1.0 : 0.0;
    case Code::kAnd: return a != 0.0 && b != 0.0 ? 1.0 : 0.0;
    case Code::kOr: return a != 0.0 || b != 0.0 ? 1.0 : 0.0;
    default: return a;  // (not a binary operator: the compiler emits none here)
  }
}

}  // namespace

TableMonitorEvaluator::TableMonitorEvaluator(const TableMonitorSet& set) {
  int deepest = 0;
  for (const int i : set.order()) {
    const TableMonitor& m = set.monitor(i);
    entries_.push_back({static_cast<uint32_t>(ops_.size()), static_cast<uint32_t>(m.program.size()), m.slot, m.kind,
                        m.hold, std::numeric_limits<double>::quiet_NaN()});
    ops_.insert(ops_.end(), m.program.begin(), m.program.end());
    deepest = std::max(deepest, m.stack);
  }
  stack_.assign(static_cast<size_t>(deepest), 0.0);
}

void TableMonitorEvaluator::Reset() {
  for (Entry& e : entries_) e.since = std::numeric_limits<double>::quiet_NaN();
}

void TableMonitorEvaluator::Evaluate(double time, MonitorValues& values) {
  for (Entry& e : entries_) {
    double* top = stack_.data();  // one past the last value pushed
    const MonitorOp* op = ops_.data() + e.first_op;
    const MonitorOp* const end = op + e.op_count;
    for (; op != end; ++op) {
      switch (op->code) {
        case Code::kNumber: *top++ = op->value; break;
        case Code::kBool: *top++ = values.Bool(op->slot) ? 1.0 : 0.0; break;
        case Code::kScalar: *top++ = values.Scalar(op->slot); break;
        case Code::kNeg: top[-1] = -top[-1]; break;
        case Code::kNot: top[-1] = top[-1] == 0.0 ? 1.0 : 0.0; break;
        case Code::kAbs: top[-1] = std::fabs(top[-1]); break;
        default:
          top[-2] = Apply(op->code, top[-2], top[-1]);
          --top;
          break;
      }
    }
    const double result = top[-1];
    if (e.kind == MonitorKind::kScalar) {
      values.SetScalar(e.slot, static_cast<float>(result));
      continue;
    }
    bool holds = result != 0.0;
    if (e.hold > 0) {
      if (!holds) {
        e.since = std::numeric_limits<double>::quiet_NaN();
      } else {
        if (e.since != e.since) e.since = time;
        // A hair of tolerance: tick times are sums of steps, 2.0 s may read 1.9999999999.
        holds = time - e.since >= e.hold - 1e-9;
      }
    }
    values.SetBool(e.slot, holds);
  }
}

}  // namespace mbl
