#include "engine/loading/attributes.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/model/registry.h"
#include "engine/infra/text.h"

namespace engine {

namespace {

using text::quote;
using text::trim;

}  // namespace

Attributes::Attributes(std::string block_id, std::string block_type, Raw raw,
                       const ExpressionScope& scope)
    : id_(std::move(block_id)), type_(std::move(block_type)), raw_(std::move(raw)), scope_(scope) {}

const std::string* Attributes::find(const std::string& name) const {
  for (const auto& [k, v] : raw_)
    if (k == name)
      return &v;
  return nullptr;
}

bool Attributes::has(const std::string& name) const {
  return find(name) != nullptr;
}

void Attributes::mark_known(const std::string& name) {
  if (!is_known(name))
    known_order_.push_back(name);
}

bool Attributes::is_known(const std::string& name) const {
  return std::find(known_order_.begin(), known_order_.end(), name) != known_order_.end();
}

void Attributes::fail(const std::string& name, const std::string& message) const {
  throw ParameterError(name, "attribute " + quote(name) + ": " + message);
}

std::string Attributes::raw(const std::string& name) {
  mark_known(name);
  const std::string* v = find(name);
  if (!v)
    throw ParameterError(name, "missing required attribute " + quote(name));
  return *v;
}

const Value& Attributes::evaluate(const std::string& name, const std::string& text) {
  Value v = scope_.evaluate(text);
  for (auto& [k, known] : evaluated_)
    if (k == name) {
      known = std::move(v);
      return known;
    }
  evaluated_.emplace_back(name, std::move(v));
  return evaluated_.back().second;
}

const Value* Attributes::evaluated(const std::string& name) const {
  for (const auto& [k, v] : evaluated_)
    if (k == name)
      return &v;
  return nullptr;
}

template <>
double Attributes::require<double>(const std::string& name) {
  const std::string text = raw(name);
  try {
    return ExpressionScope::scalar(text, evaluate(name, text));
  } catch (const ExpressionError& e) {
    fail(name, e.what());
  }
}

template <>
long Attributes::require<long>(const std::string& name) {
  const double v = require<double>(name);
  if (!(std::floor(v) == v) || std::fabs(v) > 9.007199254740992e15)
    throw ParameterError(name, "attribute " + quote(name) + " must be an integer, got " +
                                   format_value(Value::Constant(1, 1, v)));
  return static_cast<long>(v);
}

template <>
int Attributes::require<int>(const std::string& name) {
  const long v = require<long>(name);
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    throw ParameterError(
        name, "attribute " + quote(name) + " is out of range for an integer: " + std::to_string(v));
  return static_cast<int>(v);
}

template <>
bool Attributes::require<bool>(const std::string& name) {
  const std::string text = trim(raw(name));
  if (text == "true" || text == "1")
    return true;
  if (text == "false" || text == "0")
    return false;
  throw ParameterError(
      name, "attribute " + quote(name) + " must be true, false, 1 or 0, got " + quote(text));
}

template <>
std::string Attributes::require<std::string>(const std::string& name) {
  return raw(name);
}

template <>
Eigen::MatrixXd Attributes::require<Eigen::MatrixXd>(const std::string& name) {
  const std::string text = raw(name);
  try {
    return evaluate(name, text);
  } catch (const ExpressionError& e) {
    fail(name, e.what());
  }
}

template <>
Eigen::VectorXd Attributes::require<Eigen::VectorXd>(const std::string& name) {
  const Eigen::MatrixXd m = require<Eigen::MatrixXd>(name);
  if (m.cols() == 1)
    return m.col(0);
  if (m.rows() == 1)
    return m.row(0).transpose();
  fail(name, "expected a vector, got " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()));
}

const std::string* Attributes::documented_default(const std::string& name) const {
  ENGINE_DEMAND(documented_ != nullptr);  // get<T>(name) without a default needs the BlockDoc
  for (const ParamDoc& p : *documented_)
    if (p.name == name) {
      // "(...)" says what absence means and is no value: such a parameter is read with has().
      ENGINE_DEMAND(p.default_value.empty() || p.default_value.front() != '(');
      return p.default_value.empty() ? nullptr : &p.default_value;
    }
  ENGINE_DEMAND(!"the block type reads a parameter its BlockDoc does not document");
  return nullptr;
}

const ExpressionScope& Attributes::empty_scope() {
  static const ExpressionScope scope;  // no parameters; evaluate() is const and thread-safe
  return scope;
}

std::vector<std::string> Attributes::unread() const {
  std::vector<std::string> out;
  for (const auto& kv : raw_)
    if (!is_known(kv.first))
      out.push_back(kv.first);
  return out;
}

void Attributes::finish() const {
  for (const auto& [name, value] : raw_) {
    if (is_known(name))
      continue;
    std::string msg = "unknown attribute " + quote(name);
    if (known_order_.empty()) {
      msg += " (block type " + quote(type_) + " takes no attributes)";
    } else {
      msg += " (known: " + text::list(known_order_) + ")";
    }
    const auto close = closest_names(name, known_order_, 2, 1);
    if (!close.empty())
      msg += "; " + did_you_mean(close);
    throw ParameterError(name, msg);
  }
}

}  // namespace engine
