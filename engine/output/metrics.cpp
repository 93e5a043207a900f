#include "engine/output/metrics.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "engine/model/registry.h"
#include "engine/infra/text.h"

namespace engine {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class Op {
  kNumber, kColumn, kNeg, kAdd, kSub, kMul, kDiv, kPow,
  // element-wise
  kAbs, kSqrt, kExp, kLog, kSin, kCos, kTan, kAtan2,
  // reductions
  kFinal, kInitial, kMax, kMin, kMean, kRms, kIntegral, kAt, kCross, kSettle,
};

struct Function {
  const char* name;
  Op op;
  int arity;
  bool reduction;
};

constexpr Function kFunctions[] = {
    {"abs", Op::kAbs, 1, false},         {"sqrt", Op::kSqrt, 1, false},
    {"exp", Op::kExp, 1, false},         {"log", Op::kLog, 1, false},
    {"sin", Op::kSin, 1, false},         {"cos", Op::kCos, 1, false},
    {"tan", Op::kTan, 1, false},         {"atan2", Op::kAtan2, 2, false},
    {"final", Op::kFinal, 1, true},      {"initial", Op::kInitial, 1, true},
    {"max", Op::kMax, 1, true},          {"min", Op::kMin, 1, true},
    {"mean", Op::kMean, 1, true},        {"rms", Op::kRms, 1, true},
    {"integral", Op::kIntegral, 1, true}, {"at", Op::kAt, 2, true},
    {"cross", Op::kCross, 3, true},      {"settle", Op::kSettle, 2, true},
};

const Function* find_function(std::string_view name) {
  for (const auto& f : kFunctions)
    if (name == f.name) return &f;
  return nullptr;
}

std::string quoted_metric(std::string_view text) {
  return "metric \"" + text::clip(text) + "\"";
}

}  // namespace

struct Metric::Node {
  Op op = Op::kNumber;
  double number = 0.0;
  std::string column;
  const char* function = "";  ///< name, for messages
  bool scalar = true;         ///< a single value (not one per row)
  int depth = 1;              ///< levels of the tree below and including this node
  std::vector<std::unique_ptr<Node>> args;
};

namespace {

using Node = Metric::Node;

// Recursive descent over
//   expr  = term (('+' | '-') term)*
//   term  = unary (('*' | '/') unary)*
//   unary = ('-' | '+') unary | power
//   power = primary ('^' unary)?
//   primary = number | column | '"' name '"' | name '(' expr (',' expr)* ')' | '(' expr ')'
class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  std::unique_ptr<Node> parse() {
    auto n = expr();
    skip();
    if (i_ < s_.size()) fail(i_, "expected an operator or the end, found " + found());
    return n;
  }

 private:
  [[noreturn]] void fail(std::size_t pos, const std::string& what) const {
    throw MetricError(quoted_metric(s_) + " at character " + std::to_string(pos + 1) + ": " +
                      what);
  }
  void skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  std::string found() const {
    if (i_ >= s_.size()) return "the end";
    return "'" + std::string(1, s_[i_]) + "'";
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  // Evaluation, columns() and the destruction of the tree recurse once per level of the tree,
  // and the parse once per unary() (every nested unary operator, parenthesis, function call
  // and power passes through it): both are bounded (kMaxMetricDepth) before the stack is. A
  // chain a+b+c+... is as deep as it is long.
  [[noreturn]] void too_deep(std::size_t pos) const {
    fail(pos, "the expression nests deeper than " + std::to_string(kMaxMetricDepth) +
                  " levels (each operator, function call and parenthesis adds one)");
  }
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser) : p(parser) {
      if (++p.depth_ > kMaxMetricDepth) p.too_deep(p.i_);
    }
    ~Nest() { --p.depth_; }
  };
  std::unique_ptr<Node> make(Op op, std::unique_ptr<Node> a, std::unique_ptr<Node> b) const {
    auto n = std::make_unique<Node>();
    n->op = op;
    n->scalar = a->scalar && (!b || b->scalar);
    n->depth = 1 + std::max(a->depth, b ? b->depth : 0);
    if (n->depth > kMaxMetricDepth) too_deep(i_);
    n->args.push_back(std::move(a));
    if (b) n->args.push_back(std::move(b));
    return n;
  }

  std::unique_ptr<Node> expr() {
    auto n = term();
    for (;;) {
      if (eat('+'))
        n = make(Op::kAdd, std::move(n), term());
      else if (eat('-'))
        n = make(Op::kSub, std::move(n), term());
      else
        return n;
    }
  }
  std::unique_ptr<Node> term() {
    auto n = unary();
    for (;;) {
      if (eat('*'))
        n = make(Op::kMul, std::move(n), unary());
      else if (eat('/'))
        n = make(Op::kDiv, std::move(n), unary());
      else
        return n;
    }
  }
  std::unique_ptr<Node> unary() {
    const Nest nest(*this);
    if (eat('-')) return make(Op::kNeg, unary(), nullptr);
    if (eat('+')) return unary();
    return power();
  }
  std::unique_ptr<Node> power() {
    auto n = primary();
    if (eat('^')) n = make(Op::kPow, std::move(n), unary());
    return n;
  }
  std::unique_ptr<Node> primary() {
    skip();
    if (i_ >= s_.size()) fail(i_, "expected an expression, found the end");
    const char c = s_[i_];
    if (std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '.' && i_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_ + 1]))))
      return number();
    if (c == '"') {
      const std::size_t start = i_;
      const auto close = s_.find('"', i_ + 1);
      if (close == std::string_view::npos) fail(start, "unterminated quoted column name");
      auto n = std::make_unique<Node>();
      n->op = Op::kColumn;
      n->scalar = false;
      n->column = std::string(s_.substr(i_ + 1, close - i_ - 1));
      if (n->column.empty()) fail(start, "empty quoted column name");
      i_ = close + 1;
      return n;
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    if (c == '(') {
      ++i_;
      auto n = expr();
      if (!eat(')')) fail(i_, "expected ')', found " + found());
      return n;
    }
    fail(i_, "expected an expression, found " + found());
  }
  std::unique_ptr<Node> number() {
    const std::size_t start = i_;
    std::string digits;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.'))
      digits += s_[i_++];
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      std::size_t j = i_ + 1;
      if (j < s_.size() && (s_[j] == '+' || s_[j] == '-')) ++j;
      if (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) {
        while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j]))) ++j;
        digits += std::string(s_.substr(i_, j - i_));
        i_ = j;
      }
    }
    char* end = nullptr;
    const double v = std::strtod(digits.c_str(), &end);
    if (*end != '\0') fail(start, "malformed number '" + digits + "'");
    if (i_ < s_.size() && (std::isalpha(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      fail(i_, "expected an operator after the number '" + digits + "', found " + found());
    auto n = std::make_unique<Node>();
    n->op = Op::kNumber;
    n->number = v;
    return n;
  }
  std::unique_ptr<Node> name() {
    const std::size_t start = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == '.'))
      ++i_;
    const std::string id(s_.substr(start, i_ - start));
    skip();
    if (i_ >= s_.size() || s_[i_] != '(') {
      auto n = std::make_unique<Node>();
      n->op = Op::kColumn;
      n->scalar = false;
      n->column = id;
      return n;
    }
    const Function* f = find_function(id);
    if (!f) {
      std::vector<std::string> names;
      for (const auto& fn : kFunctions) names.emplace_back(fn.name);
      std::string msg = "unknown function '" + id + "'";
      const auto close = closest_names(id, names, 2, 1);
      if (!close.empty()) msg += " (" + did_you_mean(close) + ")";
      fail(start, msg + "; functions: " + text::join(names));
    }
    ++i_;  // '('
    auto n = std::make_unique<Node>();
    n->op = f->op;
    n->function = f->name;
    std::vector<std::size_t> arg_pos;
    std::size_t given = 0;  // arguments beyond the arity are parsed and counted, not kept
    skip();
    if (i_ < s_.size() && s_[i_] == ')') {
      ++i_;
    } else {
      for (;;) {
        skip();
        ++given;
        if (static_cast<int>(n->args.size()) < f->arity) {
          arg_pos.push_back(i_);
          n->args.push_back(expr());
          n->depth = std::max(n->depth, 1 + n->args.back()->depth);
          if (n->depth > kMaxMetricDepth) too_deep(i_);
        } else {
          (void)expr();
        }
        if (eat(',')) continue;
        if (eat(')')) break;
        fail(i_, "expected ',' or ')', found " + found());
      }
    }
    if (given != static_cast<std::size_t>(f->arity))
      fail(start, std::string(f->name) + "() takes " + std::to_string(f->arity) + " argument" +
                      (f->arity == 1 ? "" : "s") + ", got " + std::to_string(given));
    // Which arguments must be scalars (a single value, not a column expression).
    auto need_scalar = [&](std::size_t k, const char* what) {
      if (!n->args[k]->scalar)
        fail(arg_pos[k], std::string(f->name) + "(): " + what +
                             " must be a scalar (a number or a reduction such as final(...)), "
                             "got a column expression");
    };
    if (f->op == Op::kAt) need_scalar(0, "the time T");
    if (f->op == Op::kCross) need_scalar(1, "the level x0");
    if (f->op == Op::kSettle) need_scalar(1, "the tolerance tol");
    if (f->reduction) {
      n->scalar = true;
    } else {
      n->scalar = true;
      for (const auto& a : n->args) n->scalar = n->scalar && a->scalar;
    }
    return n;
  }

  std::string_view s_;
  std::size_t i_ = 0;
  int depth_ = 0;
};

// A value during evaluation: one number, or one per kept row.
struct MetricValue {
  bool scalar = true;
  double s = 0.0;
  std::vector<double> v;
  double operator[](std::size_t k) const { return scalar ? s : v[k]; }
};

class Evaluator {
 public:
  Evaluator(const Log& log, const std::string& text) : log_(log), text_(text) {
    rows_ = log.cols() ? log.data.size() / static_cast<std::size_t>(log.cols()) : 0;
  }

  MetricValue eval(const Node& n) const {
    switch (n.op) {
      case Op::kNumber:
        return {true, n.number, {}};
      case Op::kColumn: {
        const int c = column_index(n.column);
        MetricValue r{false, 0.0, std::vector<double>(rows_)};
        for (std::size_t k = 0; k < rows_; ++k) r.v[k] = log_.at(static_cast<long long>(k), c);
        return r;
      }
      case Op::kNeg: return map(eval(*n.args[0]), [](double a) { return -a; });
      case Op::kAbs: return map(eval(*n.args[0]), [](double a) { return std::fabs(a); });
      case Op::kSqrt: return map(eval(*n.args[0]), [](double a) { return std::sqrt(a); });
      case Op::kExp: return map(eval(*n.args[0]), [](double a) { return std::exp(a); });
      case Op::kLog: return map(eval(*n.args[0]), [](double a) { return std::log(a); });
      case Op::kSin: return map(eval(*n.args[0]), [](double a) { return std::sin(a); });
      case Op::kCos: return map(eval(*n.args[0]), [](double a) { return std::cos(a); });
      case Op::kTan: return map(eval(*n.args[0]), [](double a) { return std::tan(a); });
      case Op::kAdd: return zip(n, [](double a, double b) { return a + b; });
      case Op::kSub: return zip(n, [](double a, double b) { return a - b; });
      case Op::kMul: return zip(n, [](double a, double b) { return a * b; });
      case Op::kDiv: return zip(n, [](double a, double b) { return a / b; });
      case Op::kPow: return zip(n, [](double a, double b) { return std::pow(a, b); });
      case Op::kAtan2: return zip(n, [](double a, double b) { return std::atan2(a, b); });
      default:
        return {true, reduce(n), {}};
    }
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw MetricError(quoted_metric(text_) + ": " + what);
  }

  int column_index(const std::string& name) const {
    const int c = log_.find(name);
    if (c >= 0) return c;
    std::string msg = "unknown column " + text::quote(name);
    const auto close =
        closest_names(name, log_.columns, std::max(2, static_cast<int>(name.size()) / 3), 1);
    if (!close.empty())
      msg += " (" + did_you_mean(close) + ")";
    else
      msg += " (columns: " + text::list(log_.columns) + ")";
    fail(msg);
  }

  template <class F>
  static MetricValue map(MetricValue a, F f) {
    if (a.scalar) return {true, f(a.s), {}};
    for (double& x : a.v) x = f(x);
    return a;
  }
  template <class F>
  MetricValue zip(const Node& n, F f) const {
    const MetricValue a = eval(*n.args[0]);
    const MetricValue b = eval(*n.args[1]);
    if (a.scalar && b.scalar) return {true, f(a.s, b.s), {}};
    MetricValue r{false, 0.0, std::vector<double>(rows_)};
    for (std::size_t k = 0; k < rows_; ++k) r.v[k] = f(a[k], b[k]);
    return r;
  }

  double t(std::size_t k) const { return log_.at(static_cast<long long>(k), 0); }

  double reduce(const Node& n) const {
    const std::size_t N = rows_;
    switch (n.op) {
      case Op::kFinal: return eval(*n.args[0])[N - 1];
      case Op::kInitial: return eval(*n.args[0])[0];
      case Op::kMax:
      case Op::kMin: {
        const MetricValue e = eval(*n.args[0]);
        double m = e[0];
        for (std::size_t k = 0; k < N; ++k) {
          if (std::isnan(e[k])) return kNaN;
          m = n.op == Op::kMax ? std::max(m, e[k]) : std::min(m, e[k]);
        }
        return m;
      }
      case Op::kMean:
      case Op::kRms: {
        const MetricValue e = eval(*n.args[0]);
        double sum = 0.0;
        for (std::size_t k = 0; k < N; ++k) sum += n.op == Op::kMean ? e[k] : e[k] * e[k];
        const double mean = sum / static_cast<double>(N);
        return n.op == Op::kMean ? mean : std::sqrt(mean);
      }
      case Op::kIntegral: {
        const MetricValue e = eval(*n.args[0]);
        double sum = 0.0;
        for (std::size_t k = 1; k < N; ++k) sum += 0.5 * (t(k) - t(k - 1)) * (e[k] + e[k - 1]);
        return sum;
      }
      case Op::kAt: {
        const double T = eval(*n.args[0]).s;
        const double t0 = t(0), t1 = t(N - 1);
        if (!(T >= t0 && T <= t1))
          fail("at(" + text::format_number(T) + ", ...): the time is outside the logged span [" +
               text::format_number(t0) + ", " + text::format_number(t1) + "] s");
        const MetricValue e = eval(*n.args[1]);
        std::size_t lo = 0, hi = N - 1;  // first row with t >= T, by bisection
        while (lo < hi) {
          const std::size_t mid = lo + (hi - lo) / 2;
          if (t(mid) < T)
            lo = mid + 1;
          else
            hi = mid;
        }
        if (t(lo) == T || lo == 0) return e[lo];
        const double f = (T - t(lo - 1)) / (t(lo) - t(lo - 1));
        return e[lo - 1] + f * (e[lo] - e[lo - 1]);
      }
      case Op::kCross: {
        const MetricValue x = eval(*n.args[0]);
        const double x0 = eval(*n.args[1]).s;
        const MetricValue e = eval(*n.args[2]);
        for (std::size_t k = 0; k < N; ++k) {
          const double d = x[k] - x0;
          if (d == 0.0) return e[k];
          if (k == 0) continue;
          const double dp = x[k - 1] - x0;
          if ((dp < 0.0 && d > 0.0) || (dp > 0.0 && d < 0.0)) {
            const double f = dp / (dp - d);
            return e[k - 1] + f * (e[k] - e[k - 1]);
          }
        }
        return kNaN;
      }
      case Op::kSettle: {
        const double tol = eval(*n.args[1]).s;
        if (!(tol >= 0.0))
          fail("settle(..., tol): tol must be >= 0, got " + text::format_number(tol));
        const MetricValue e = eval(*n.args[0]);
        auto inside = [&](std::size_t k) { return std::fabs(e[k]) <= tol; };
        if (!inside(N - 1)) return kNaN;
        std::size_t k = N - 1;
        while (k > 0 && inside(k - 1)) --k;
        return t(k);
      }
      default:
        ENGINE_DEMAND(false);
        return kNaN;
    }
  }

  const Log& log_;
  const std::string& text_;
  std::size_t rows_ = 0;
};

void collect_columns(const Node& n, std::vector<std::string>& out) {
  auto add = [&](const std::string& c) {
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  };
  if (n.op == Op::kColumn) add(n.column);
  if (n.op == Op::kIntegral || n.op == Op::kAt || n.op == Op::kSettle) add("t");
  for (const auto& a : n.args) collect_columns(*a, out);
}

}  // namespace

Metric Metric::parse(std::string_view text) {
  if (text::is_blank(text)) throw MetricError(quoted_metric(text) + ": empty metric");
  Metric m;
  m.text_ = std::string(text);
  std::shared_ptr<Node> root = Parser(m.text_).parse();
  if (!root->scalar)
    throw MetricError(quoted_metric(text) +
                      ": is a column expression, not a scalar; reduce it over the rows, e.g. "
                      "final(...), max(...), mean(...), at(T, ...)");
  m.root_ = std::move(root);
  return m;
}

double Metric::evaluate(const Log& log) const {
  ENGINE_DEMAND(root_ != nullptr);
  if (!log.kept())
    throw MetricError(quoted_metric(text_) +
                      ": the log's rows were streamed to a file and not kept in memory");
  if (log.cols() == 0 || log.data.empty())
    throw MetricError(quoted_metric(text_) + ": the log has no rows");
  if (log.columns.front() != "t")
    throw MetricError(quoted_metric(text_) + ": the log's first column is " +
                      text::quote(log.columns.front()) + ", expected 't'");
  return Evaluator(log, text_).eval(*root_).s;
}

std::vector<std::string> Metric::columns() const {
  std::vector<std::string> out;
  if (root_) collect_columns(*root_, out);
  return out;
}

}  // namespace engine
