#pragma once
/// Parameter checks shared by the basic block library (sources, math, continuous, discrete,
/// nonlinear). Each throws engine::ParameterError naming the parameter, what was expected and
/// what was got.

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/infra/errors.h"

namespace blocks::checks {

/// Short text of a number for messages: 0.1 -> "0.1", 1e-12 -> "1e-12".
inline std::string num(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

inline double finite(const std::string& name, double v) {
  if (!std::isfinite(v))
    throw engine::ParameterError(name, "expected a finite number, got " + num(v));
  return v;
}

inline const Eigen::MatrixXd& finite(const std::string& name, const Eigen::MatrixXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v.data()[i]))
      throw engine::ParameterError(name, "expected finite entries, got " + num(v.data()[i]) +
                                             " at element " + std::to_string(i + 1));
  return v;
}

/// A 1-based index stored as a double: must be an integer >= 1.
inline int index1(const std::string& name, double v) {
  if (!(v >= 1.0) || v != std::floor(v) || v > 1e9)
    throw engine::ParameterError(name, "expected integer indices >= 1, got " + num(v));
  return static_cast<int>(v);
}

/// Entries of a vector attribute that must be integers (widths, indices).
inline std::vector<int> integers(const std::string& name, const Eigen::VectorXd& v) {
  std::vector<int> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v[i] != std::floor(v[i]) || std::abs(v[i]) > 1e9)
      throw engine::ParameterError(
          name, "expected integers, got " + num(v[i]) + " at element " + std::to_string(i + 1));
    out.push_back(static_cast<int>(v[i]));
  }
  return out;
}

/// Count of something (inputs, outputs): integer in [lo, 1000].
inline int count(const std::string& name, int v, int lo = 1) {
  if (v < lo || v > 1000)
    throw engine::ParameterError(
        name, "expected an integer >= " + std::to_string(lo) + ", got " + std::to_string(v));
  return v;
}

}  // namespace blocks::checks
