#include "blocks/sources/time_table.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

#include "engine/infra/errors.h"
#include "engine/model/eval.h"

namespace blocks {

namespace time_table {
const char* const kInterpolationChoices = "linear | zoh | cubic";
const char* const kExtrapolationChoices = "hold | linear | zero | error";
const char* const kNotes =
    "No inputs, no states. Memory 'interval' (the data interval of t, -1 before the first "
    "time) selects the piece; it changes only at major steps, when the zero crossing "
    "t - t_next (the next data time) fires or from t at t0, so no solver step straddles a "
    "data time and a jump (zoh, zero) happens at the located major step, as Step's. The "
    "output is right-continuous: at a jump it takes the value after it (zero: y = 0 from the "
    "last time on). cubic is the not-a-knot spline (SciPy's CubicSpline default); its linear "
    "extrapolation continues the tangent at the end; zoh does not take linear extrapolation. "
    "error stops the run at the first major step outside [t_first, t_last]. Simulink's From "
    "Workspace/From File interpolate linearly or hold, and extrapolate linearly, with zero or "
    "by holding after the data only (linearly before it); here one extrapolation rule applies "
    "at both ends, and cyclic repetition is not offered.";
}  // namespace time_table

namespace time_table {

std::string text_of(double v) { return engine::format_double(v); }

}  // namespace time_table


TimeTable::Interpolation TimeTable::interpolation_of(const std::string& text) {
  if (text == "linear") return Interpolation::kLinear;
  if (text == "zoh") return Interpolation::kZoh;
  if (text == "cubic") return Interpolation::kCubic;
  throw engine::ParameterError("interpolation",
                               "expected one of linear, zoh, cubic, got '" + text + "'");
}

TimeTable::Extrapolation TimeTable::extrapolation_of(const std::string& text) {
  if (text == "hold") return Extrapolation::kHold;
  if (text == "linear") return Extrapolation::kLinear;
  if (text == "zero") return Extrapolation::kZero;
  if (text == "error") return Extrapolation::kError;
  throw engine::ParameterError("extrapolation",
                               "expected one of hold, linear, zero, error, got '" + text + "'");
}

TimeTable::TimeTable(std::string id, std::string type, Eigen::VectorXd t, Eigen::MatrixXd values,
                     Interpolation interpolation, Extrapolation extrapolation,
                     const std::string& t_name, const std::string& values_name)
    : Block(std::move(id), std::move(type)),
      t_(std::move(t)),
      interp_(interpolation),
      extrap_(extrapolation) {
  interp::check_strictly_increasing(t_name, t_);
  const Eigen::Index n = t_.size();
  if ((values.rows() == 1 || values.cols() == 1) && values.size() == n) {
    v_ = Eigen::Map<const Eigen::MatrixXd>(values.data(), n, 1);  // one value per time
  } else if (values.rows() == n && values.cols() >= 1) {
    v_ = std::move(values);
  } else {
    throw engine::ParameterError(
        values_name, "expected one value per time, or a matrix with one row per time (" +
                         std::to_string(n) + " times), got a " + std::to_string(values.rows()) +
                         " x " + std::to_string(values.cols()) + " matrix");
  }
  for (Eigen::Index k = 0; k < v_.size(); ++k)
    if (!std::isfinite(v_.data()[k]))
      throw engine::ParameterError(values_name,
                                   "expected finite values, got " + time_table::text_of(v_.data()[k]) +
                                       " at element " + std::to_string(k + 1));
  if (interp_ == Interpolation::kZoh && extrap_ == Extrapolation::kLinear)
    throw engine::ParameterError("extrapolation",
                                 "expected hold, zero or error with interpolation 'zoh' (a "
                                 "piecewise-constant signal has no slope to continue), got "
                                 "'linear'");
  if (interp_ == Interpolation::kCubic) spline_ = interp::CubicSpline(t_, v_);
  const int m = static_cast<int>(v_.cols());
  declare_output("out", engine::Shape::vector(m), &TimeTable::calc_y, engine::kNoFeedthrough,
                 "-", "the data interpolated at t", "columns of the data");
  interval_ = declare_mode("interval", engine::SizeRule::fixed(1), -1.0);
  next_ = declare_zero_crossing("t - t_next", engine::SizeRule::fixed(1));
}

int TimeTable::interval_of(double t, int hint) const {
  const int n = static_cast<int>(t_.size());
  if (t < t_[0]) return -1;
  if (t >= t_[n - 1]) return n - 1;
  return interp::find_interval(std::span<const double>(t_.data(), t_.size()), t,
                               std::clamp(hint, 0, n - 2));
}

// The segment of interval i (0 <= i <= n-2) at t, as scipy.interpolate.interp1d computes it.
double TimeTable::line(int i, double t, int j) const {
  const double slope = (v_(i + 1, j) - v_(i, j)) / (t_[i + 1] - t_[i]);
  return slope * (t - t_[i]) + v_(i, j);
}

double TimeTable::value(int k, double t, int j) const {
  const int n = static_cast<int>(t_.size());
  if (k < 0 || k >= n - 1) {  // outside the data: the extrapolation
    const bool before = k < 0;
    const int end = before ? 0 : n - 1;
    switch (extrap_) {
      case Extrapolation::kZero:
        return 0.0;
      case Extrapolation::kHold:
      case Extrapolation::kError:
        return v_(end, j);
      case Extrapolation::kLinear:
        if (interp_ == Interpolation::kCubic) {
          const int piece = before ? 0 : n - 2;
          return v_(end, j) + spline_.slope(piece, t_[end], j) * (t - t_[end]);
        }
        return line(before ? 0 : n - 2, t, j);
    }
  }
  switch (interp_) {
    case Interpolation::kZoh:
      return v_(k, j);
    case Interpolation::kCubic:
      return spline_.value(k, t, j);
    case Interpolation::kLinear:
      break;
  }
  return line(k, t, j);
}

void TimeTable::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const int k = static_cast<int>(ev.memory(interval_)[0]);
  const double t = ev.t();
  for (Eigen::Index j = 0; j < y.size(); ++j) y[j] = value(k, t, static_cast<int>(j));
}

void TimeTable::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  const int n = static_cast<int>(t_.size());
  const int k = static_cast<int>(ev.memory(interval_)[0]);
  g[0] = ev.t() - t_[std::min(k + 1, n - 1)];
}

bool TimeTable::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const int n = static_cast<int>(t_.size());
  const double t = ev.t();
  auto mem = m.memory(interval_);
  const int was = static_cast<int>(mem[0]);
  int k = std::max(was, interval_of(t, was));  // time only increases
  // A located crossing counts even if the root time is a rounding error short of t_next (or
  // past the last time: that major step is still the data's end).
  const bool crossed = ev.zero_crossing_fired(next_) > 0 && was < n - 1;
  if (crossed) k = std::max(k, was + 1);
  if (extrap_ == Extrapolation::kError && (t < t_[0] || (t > t_[n - 1] && !(crossed && was == n - 2))))
    throw std::runtime_error("t = " + time_table::text_of(t) + " is outside the data's time range [" +
                             time_table::text_of(t_[0]) + ", " + time_table::text_of(t_[n - 1]) +
                             "] (extrapolation 'error')");
  if (k == was) return false;
  mem[0] = static_cast<double>(k);
  return true;
}

bool TimeTable::output_jacobian(engine::OutputPort, const engine::Eval&,
                                engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks
