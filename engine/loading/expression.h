#pragma once
/// Parameter expressions (muparser) over named values.
///
/// A value is a real matrix: a scalar is 1x1, an n-vector n x 1. Text forms accepted by
/// evaluate():
///   "mu*(1-2^2)"          scalar expression over scalar names and constants (pi, e)
///   "[a b c]" "[1, 2, 3]" row literal -> returned as an n x 1 column vector
///   "[a b; c d]"          matrix literal, rows separated by ';'
///   "v"                   a vector/matrix name on its own
/// Inside brackets, elements are separated by spaces or commas, MATLAB-style: "a - b" is one
/// element, "a -b" two. An element may be a vector name (concatenated into the row).
/// Functions: muparser's built-ins (sin cos tan asin acos atan sinh cosh tanh sqrt exp ln log
/// log10 log2 abs sign rint min max sum avg, "?:") plus atan2(y,x), floor, ceil, fmod, pow,
/// hypot.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

using Value = Eigen::MatrixXd;

/// A malformed or unevaluable expression; what() names the expression and the problem, e.g.
/// "in 'mu*(1-': Unexpected end of expression at position 6" (muparser's wording).
class ExpressionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The muparser instance expressions are evaluated with, owned by whoever evaluates: one per
/// load (engine/loading/xml_loader.cpp) and one per re-evaluation (engine/compiling/reinit.cpp), handed to every
/// scope of that load. It holds no values between evaluations (each one clears its constants
/// and defines the ones its expression names), so one parser serves every scope of a load;
/// it remembers the results of recent evaluations by expression text and the values of the
/// names the text uses (what a result depends on), so a text repeated across a diagram is
/// parsed once. Like any object with state it belongs to one thread at a time.
class ExpressionParser {
 public:
  ExpressionParser();
  ~ExpressionParser();
  ExpressionParser(const ExpressionParser&) = delete;
  ExpressionParser& operator=(const ExpressionParser&) = delete;

 private:
  friend class ExpressionScope;
  struct Impl;  // muparser with blocksim's functions (engine/loading/muparser_support.h)
  std::unique_ptr<Impl> impl_;
};

/// Named values and the evaluation of expressions over them.
///
/// Plain numbers ("2", "-1.5e-3", and the elements of "[1 2; 3 4]") are read directly
/// (std::from_chars, the same correctly rounded value muparser reads); anything else goes
/// through the ExpressionParser the scope was given (copies share it: the loader's inline
/// subsystems), or, without one, through a parser built for that one evaluation. A scope holds
/// no cache: evaluate() changes nothing in it.
class ExpressionScope {
 public:
  /// A scope with the constants pi and e, evaluating with `parser` (not owned; it must outlive
  /// the scope), or with a parser per evaluation when null.
  explicit ExpressionScope(ExpressionParser* parser);
  ExpressionScope() : ExpressionScope(nullptr) {}

  void set(const std::string& name, Value value);
  void set(const std::string& name, double value) { set(name, Value::Constant(1, 1, value)); }
  const Value* find(const std::string& name) const;
  std::vector<std::string> names() const;

  /// Evaluate an expression or a bracket literal. Throws ExpressionError.
  Value evaluate(const std::string& text) const;
  /// Evaluate and demand a scalar. Throws ExpressionError.
  double evaluate_scalar(const std::string& text) const;
  /// The scalar `v` (what `text` evaluated to); throws ExpressionError as evaluate_scalar does
  /// when it is not 1x1.
  static double scalar(const std::string& text, const Value& v);

  /// String parameters (`<param type="string">`): used as text, never evaluated.
  void set_string(const std::string& name, std::string text);
  const std::string* find_string(const std::string& name) const;
  /// Replace every `${name}` in `text` by the string parameter `name` (a numeric parameter is
  /// written as its formatted value). Throws ExpressionError for an unknown name or an
  /// unterminated `${`.
  std::string substitute(const std::string& text) const;

 private:
  std::map<std::string, Value> values_;
  std::map<std::string, std::string> strings_;
  ExpressionParser* parser_ = nullptr;  // the owner's (see ExpressionParser), or none
};

/// Format a value for messages and metadata: "2", "[1 2 3]", "[1 2; 3 4]".
std::string format_value(const Value& v);

/// True if `name` is a valid identifier for parameters and ids ([A-Za-z_][A-Za-z0-9_]*).
bool is_identifier(const std::string& name);

}  // namespace engine
