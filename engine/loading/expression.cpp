#include "engine/loading/expression.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <numbers>
#include <optional>
#include <string_view>

#include "engine/loading/muparser_support.h"
#include "engine/infra/text.h"

namespace engine {

namespace {

constexpr const char* kConstants[] = {"pi", "e"};

using text::clip;
using text::format_number;
using text::trim;

std::string shape_str(const Value& v) {
  return std::to_string(v.rows()) + "x" + std::to_string(v.cols());
}

std::string count(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " element" : " elements");
}

// Problem found while evaluating; the public entry points prefix "in '<text>': ".
struct EvalProblem {
  std::string message;
};

// Names for "known: ..." lists: user names (sorted), then the constants.
std::string known_names(const std::map<std::string, Value>& values) {
  std::vector<std::string> names;
  for (const auto& [name, value] : values)
    if (name != "pi" && name != "e")
      names.push_back(name);
  for (const char* c : kConstants)
    if (values.count(c))
      names.push_back(c);
  return text::list(names);
}

// The values the names occurring in `text` stand for (an identifier scan), in order of
// occurrence, null for a name with no value: what define_used_constants defines, and with the
// text what a muparser evaluation depends on. The work grows with the expression's length,
// not with the number of parameters, so N chained parameters evaluate in O(N log N).
void used_values(const std::string& text, const std::map<std::string, Value>& values,
                 std::vector<const std::pair<const std::string, Value>*>& out) {
  out.clear();
  const auto start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  const auto part = [&](char c) { return start(c) || std::isdigit(static_cast<unsigned char>(c)); };
  std::size_t i = 0;
  while (i < text.size()) {
    if (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.') {
      // a number, with its exponent ("1e5", "2.5E-3"): not a name
      while (i < text.size() && (part(text[i]) || text[i] == '.')) ++i;
      continue;
    }
    if (!start(text[i])) {
      ++i;
      continue;
    }
    const std::size_t b = i;
    while (i < text.size() && part(text[i])) ++i;
    const auto it = values.find(text.substr(b, i - b));
    out.push_back(it != values.end() ? &*it : nullptr);
  }
}

// Defines, as muparser constants, the scalar values among `used` (only the names the
// expression names: linear).
void define_used_constants(mu::Parser& p,
                           const std::vector<const std::pair<const std::string, Value>*>& used) {
  for (const auto* kv : used)
    if (kv && kv->second.size() == 1)
      p.DefineConst(kv->first, kv->second(0, 0));
}

std::string strip_period(std::string s) {
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  return s;
}

// True if the character can only continue an expression (never starts an element).
bool is_binary_only(char c) {
  return std::string_view("*/^)<>=&|?:").find(c) != std::string_view::npos;
}
// True if a preceding character leaves the expression unfinished.
bool is_continuing(char c) {
  return std::string_view("+-*/^(<>=!&|?:").find(c) != std::string_view::npos;
}

// Split a literal row into elements, MATLAB-style: commas always separate; a blank separates
// unless the expression obviously continues across it ("a - b", "a* b", "a *b" are one element,
// "a -b" is two).
std::vector<std::string> split_elements(const std::string& row) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  auto flush = [&] {
    std::string t = trim(cur);
    if (!t.empty())
      out.push_back(std::move(t));
    cur.clear();
  };
  const std::size_t n = row.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = row[i];
    if (c == '(' || c == '[')
      ++depth;
    if (c == ')' || c == ']')
      --depth;
    if (depth == 0 && c == ',') {
      flush();
      continue;
    }
    if (depth == 0 && std::isspace(static_cast<unsigned char>(c))) {
      std::size_t j = i;
      while (j < n && std::isspace(static_cast<unsigned char>(row[j]))) ++j;
      const std::string so_far = trim(cur);
      bool separate = !so_far.empty() && j < n;
      if (separate && is_continuing(so_far.back()))
        separate = false;
      if (separate && is_binary_only(row[j]))
        separate = false;
      if (separate && row[j] == '!' && j + 1 < n && row[j + 1] == '=')
        separate = false;
      if (separate && (row[j] == '+' || row[j] == '-')) {
        // "a - b": binary; "a -b": a new element starting with a unary sign.
        const bool blank_after = j + 1 >= n || std::isspace(static_cast<unsigned char>(row[j + 1]));
        if (blank_after)
          separate = false;
      }
      if (separate) {
        flush();
      } else {
        cur += ' ';
      }
      i = j - 1;
      continue;
    }
    cur += c;
  }
  flush();
  return out;
}

// Split at top-level occurrences of `sep` (outside parentheses and brackets).
std::vector<std::string> split_top(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '(' || c == '[')
      ++depth;
    if (c == ')' || c == ']')
      --depth;
    if (depth == 0 && c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

// A plain decimal number, optionally negated ("2", "-1.5e-3", ".5"): its value, read as
// muparser reads it (correctly rounded; "-x" is the exact negation). Anything else (names,
// operators, "inf", out-of-range exponents) is left to the parser.
std::optional<double> plain_number(std::string_view text) {
  const bool negative = !text.empty() && text.front() == '-';
  if (negative)
    text.remove_prefix(1);
  if (text.empty() || !(std::isdigit(static_cast<unsigned char>(text.front())) || text.front() == '.'))
    return std::nullopt;
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    return std::nullopt;
  return negative ? -v : v;
}

}  // namespace

// Results of the last muparser evaluations of one ExpressionParser, by expression text and the
// values of the names it uses: a diagram that writes the same expression many times (50,000
// Gains with k="-a") parses it once. A muparser evaluation depends on nothing else (its
// functions are fixed, and each evaluation defines just the constants its text names), so a
// hit returns what evaluating would. Only successful evaluations are kept; a miss evaluates as
// if there were no memo. Direct-mapped, 64 slots: bounded memory whatever the diagram.
struct ParserResultMemo {
  struct Slot {
    std::string text;
    std::vector<std::uint64_t> key;  // per name occurrence: 0 (not a scalar) or 1, bits
    double value = 0.0;
    bool full = false;
  };
  static constexpr std::size_t kSlots = 64;
  Slot slots[kSlots];

  static void make_key(const std::vector<const std::pair<const std::string, Value>*>& used,
                       std::vector<std::uint64_t>& key) {
    key.clear();
    for (const auto* kv : used) {
      if (kv && kv->second.size() == 1) {
        std::uint64_t bits = 0;
        const double v = kv->second(0, 0);
        std::memcpy(&bits, &v, sizeof bits);
        key.push_back(1);
        key.push_back(bits);
      } else {
        key.push_back(0);
      }
    }
  }
  Slot& slot(const std::string& text) { return slots[std::hash<std::string>{}(text) % kSlots]; }
};

namespace {

class Evaluator {
 public:
  // `parser` gives the scope's parser (built on first use; it may throw muparser's errors).
  // `memo`: the parser's, or null (a parser for this evaluation only).
  Evaluator(const std::map<std::string, Value>& values,
            const std::map<std::string, std::string>& strings, std::function<mu::Parser&()> parser,
            ParserResultMemo* memo)
      : values_(values), strings_(strings), parser_(std::move(parser)), memo_(memo) {}

  Value eval(const std::string& raw) const {
    const std::string text = trim(raw);
    if (text.empty())
      throw EvalProblem{"empty expression"};
    if (const auto v = plain_number(text))
      return Value::Constant(1, 1, *v);
    if (text.front() == '[')
      return literal(text);
    if (is_identifier(text)) {
      auto it = values_.find(text);
      if (it != values_.end())
        return it->second;
    }
    return Value::Constant(1, 1, scalar(text));
  }

 private:
  Value literal(const std::string& text) const {
    int depth = 0;
    std::size_t close = std::string::npos;
    for (std::size_t i = 0; i < text.size() && close == std::string::npos; ++i) {
      if (text[i] == '[' || text[i] == '(')
        ++depth;
      if (text[i] == ']' || text[i] == ')') {
        if (--depth == 0) {
          if (text[i] != ']')
            throw EvalProblem{"')' closes '[' at position " + std::to_string(i)};
          close = i;
        }
      }
    }
    if (close == std::string::npos)
      throw EvalProblem{"missing ']'"};
    if (close + 1 != text.size())
      throw EvalProblem{"unexpected text after ']' at position " + std::to_string(close + 1)};

    std::vector<std::vector<double>> rows;
    const auto row_texts = split_top(text.substr(1, close - 1), ';');
    for (std::size_t r = 0; r < row_texts.size(); ++r) {
      std::vector<double> row;
      const auto elements = split_elements(row_texts[r]);
      for (std::size_t k = 0; k < elements.size(); ++k) append(elements[k], k + 1, row);
      if (row.empty() && elements.empty())
        continue;  // "[1 2;]": empty rows are dropped
      if (!rows.empty() && row.size() != rows.front().size())
        throw EvalProblem{"row " + std::to_string(rows.size() + 1) + " has " + count(row.size()) +
                          ", row 1 has " + count(rows.front().size())};
      rows.push_back(std::move(row));
    }
    if (rows.empty())
      return Value(0, 1);
    if (rows.size() == 1) {
      Value v(rows[0].size(), 1);
      for (std::size_t i = 0; i < rows[0].size(); ++i) v(i, 0) = rows[0][i];
      return v;
    }
    Value m(rows.size(), rows[0].size());
    for (std::size_t r = 0; r < rows.size(); ++r)
      for (std::size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c];
    return m;
  }

  // Evaluate one literal element and append its entries (a vector concatenates).
  void append(const std::string& element, std::size_t index, std::vector<double>& row) const {
    Value v;
    try {
      v = eval(element);
    } catch (const EvalProblem& p) {
      throw EvalProblem{"element " + std::to_string(index) + " " + text::quote(element) + ": " +
                        p.message};
    }
    if (v.rows() != 1 && v.cols() != 1 && v.size() != 0)
      throw EvalProblem{"element " + std::to_string(index) + " " + text::quote(element) + " is " +
                        shape_str(v) + "; only scalars and vectors can be concatenated"};
    for (Eigen::Index i = 0; i < v.size(); ++i) row.push_back(v(i));
  }

  double scalar(const std::string& text) const {
    try {
      std::vector<const std::pair<const std::string, Value>*> used;
      used_values(text, values_, used);
      std::vector<std::uint64_t> key;
      ParserResultMemo::Slot* slot = nullptr;
      if (memo_) {
        ParserResultMemo::make_key(used, key);
        slot = &memo_->slot(text);
        if (slot->full && slot->text == text && slot->key == key)
          return slot->value;
      }
      mu::Parser& p = parser_();
      define_used_constants(p, used);  // only the names this expression uses: linear
      p.SetExpr(text);
      const double v = p.Eval();
      if (p.GetNumResults() != 1)
        throw EvalProblem{"one value expected, got " + std::to_string(p.GetNumResults()) +
                          " separated by ','"};
      if (std::isnan(v))
        throw EvalProblem{"result is NaN"};
      if (slot) {
        slot->text = text;
        slot->key = std::move(key);
        slot->value = v;
        slot->full = true;
      }
      return v;
    } catch (const mu::Parser::exception_type& e) {
      throw EvalProblem{describe(e, text)};
    }
  }

  std::string describe(const mu::Parser::exception_type& e, const std::string& text) const {
    const std::string token = e.GetToken();
    if (e.GetCode() == mu::ecUNASSIGNABLE_TOKEN && is_identifier(token)) {
      auto it = values_.find(token);
      if (it != values_.end())
        return "'" + token + "' is " + shape_str(it->second) +
               "; only scalar names can be used in an expression";
      std::size_t after = static_cast<std::size_t>(std::max(0, e.GetPos())) + token.size();
      while (after < text.size() && std::isspace(static_cast<unsigned char>(text[after]))) ++after;
      if (after < text.size() && text[after] == '(')
        return "unknown function " + text::quote(token);
      if (strings_.count(token))
        return "parameter " + text::quote(token) +
               " is a string (type=\"string\"), not a number; use it as ${" + clip(token) +
               "} in a text attribute";
      return "unknown name " + text::quote(token) + " (known: " + known_names(values_) + ")";
    }
    if (e.GetCode() == mu::ecUNEXPECTED_EOF)
      return "Unexpected end of expression at position " + std::to_string(text.size());
    return clip(strip_period(e.GetMsg()), 2 * text::kEchoLimit);
  }

  const std::map<std::string, Value>& values_;
  const std::map<std::string, std::string>& strings_;
  std::function<mu::Parser&()> parser_;
  ParserResultMemo* memo_;
};

}  // namespace

struct ExpressionParser::Impl {
  mu::Parser p;
  ParserResultMemo memo;  // results by text and used values (see ParserResultMemo)
};

ExpressionParser::ExpressionParser() : impl_(std::make_unique<Impl>()) {
  // Functions only: each evaluation defines the constants its expression names
  // (define_used_constants), so a chain of N parameters costs O(N), not O(N^2).
  mup::define_functions(impl_->p);
}
ExpressionParser::~ExpressionParser() = default;

ExpressionScope::ExpressionScope(ExpressionParser* parser) : parser_(parser) {
  set("pi", std::numbers::pi);
  set("e", std::numbers::e);
}

void ExpressionScope::set(const std::string& name, Value value) {
  values_[name] = std::move(value);
}

const Value* ExpressionScope::find(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? nullptr : &it->second;
}

std::vector<std::string> ExpressionScope::names() const {
  std::vector<std::string> out;
  for (const auto& kv : values_) out.push_back(kv.first);
  return out;
}

Value ExpressionScope::evaluate(const std::string& text) const {
  if (const auto v = plain_number(trim(text)))  // the common case: no parser needed
    return Value::Constant(1, 1, *v);
  std::unique_ptr<ExpressionParser> own;  // only without the owner's parser
  ExpressionParser* parser = parser_;
  auto get = [&]() -> mu::Parser& {
    if (!parser) {
      own = std::make_unique<ExpressionParser>();
      parser = own.get();
    }
    mu::Parser& p = parser->impl_->p;
    p.ClearConst();  // another scope's (or an earlier value's) constants must not leak in
    mup::define_constants(p);  // muparser's own names (_pi, _e), correctly rounded
    return p;
  };
  try {
    return Evaluator(values_, strings_, get, parser_ ? &parser_->impl_->memo : nullptr).eval(text);
  } catch (const EvalProblem& p) {
    throw ExpressionError("in " + text::quote(trim(text)) + ": " + p.message);
  }
}

void ExpressionScope::set_string(const std::string& name, std::string text) {
  strings_[name] = std::move(text);
}

const std::string* ExpressionScope::find_string(const std::string& name) const {
  const auto it = strings_.find(name);
  return it == strings_.end() ? nullptr : &it->second;
}

std::string ExpressionScope::substitute(const std::string& text) const {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find("${", i);
    if (open == std::string::npos) {
      out.append(text, i, std::string::npos);
      break;
    }
    out.append(text, i, open - i);
    const std::size_t close = text.find('}', open + 2);
    if (close == std::string::npos)
      throw ExpressionError("in " + text::quote(text) + ": unterminated '${' at position " +
                            std::to_string(open + 1));
    const std::string name = text.substr(open + 2, close - open - 2);
    if (const std::string* sv = find_string(name)) {
      out += *sv;
    } else if (const Value* v = find(name)) {
      out += format_value(*v);
    } else {
      std::vector<std::string> known;
      for (const auto& [k, _] : strings_) known.push_back(k);
      throw ExpressionError(
          "in " + text::quote(text) + ": unknown parameter " + text::quote(name) +
          (known.empty() ? "" : " (string parameters: " + text::list(known) + ")"));
    }
    i = close + 1;
  }
  return out;
}

double ExpressionScope::evaluate_scalar(const std::string& text) const {
  return scalar(text, evaluate(text));
}

double ExpressionScope::scalar(const std::string& text, const Value& v) {
  if (v.rows() != 1 || v.cols() != 1)
    throw ExpressionError("in " + text::quote(trim(text)) + ": expected a scalar, got " +
                          shape_str(v));
  return v(0, 0);
}

std::string format_value(const Value& v) {
  if (v.rows() == 1 && v.cols() == 1)
    return format_number(v(0, 0));
  std::string s = "[";
  if (v.rows() == 1 || v.cols() == 1) {
    for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? " " : "") + format_number(v(i));
    return s + "]";
  }
  for (Eigen::Index r = 0; r < v.rows(); ++r) {
    if (r)
      s += "; ";
    for (Eigen::Index c = 0; c < v.cols(); ++c) s += (c ? " " : "") + format_number(v(r, c));
  }
  return s + "]";
}

bool is_identifier(const std::string& name) {
  if (name.empty())
    return false;
  const auto alpha = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  if (!alpha(name[0]))
    return false;
  for (char c : name)
    if (!alpha(c) && !std::isdigit(static_cast<unsigned char>(c)))
      return false;
  return true;
}

}  // namespace engine
