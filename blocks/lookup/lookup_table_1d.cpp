#include "blocks/lookup/lookup_table_1d.h"

#include <cmath>
#include <limits>
#include <span>

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kLookupTable1DRegistration{
    {.type = "LookupTable1D",
     .category = "lookup",
     .summary = "y = f(u) interpolated in a 1-D table, element-wise",
     .params = {{"breakpoints", "vector", "", "-", "input values x_i, strictly increasing",
                 "[0 1 2]", "strictly increasing, >= 2 values"},
                {"table", "vector", "", "-", "output values y_i, one per breakpoint", "[0 1 4]",
                 "finite"},
                {"interpolation", "string", "linear", "-",
                 "'linear', 'nearest' (a tie goes to the upper point), 'previous', 'next' or "
                 "'cubic' (not-a-knot spline)",
                 "", "linear|nearest|previous|next|cubic"},
                {"extrapolation", "string", "clip", "-",
                 "outside the breakpoints: 'clip' (the end values) or 'linear' (linear and "
                 "cubic interpolation only)",
                 "", "clip|linear"}},
     .equation = "linear: y = y_i + (u - x_i) (y_{i+1} - y_i) / (x_{i+1} - x_i) for x_i <= u < "
                 "x_{i+1}; nearest: y_i or y_{i+1}, whichever breakpoint is closer (y_{i+1} at "
                 "the midpoint); previous: y_i; next: y_{i+1} (y_i when u = x_i); cubic: the "
                 "not-a-knot cubic spline through (x_i, y_i) (2 points: the line, 3: the "
                 "parabola). Outside [x_1, x_n]: clip: y_1 or y_n; linear: the end segment's "
                 "line (cubic: the line through the end point with the spline's end slope)",
     .reference = "",
     .notes = "Stateless; out feeds through from in; element-wise on a vector or matrix input. "
              "At a breakpoint the output is its table value exactly. No zero crossings, as "
              "Simulink's lookup tables: a variable-step solver is not told where the slope "
              "changes (linear) or the output jumps (nearest, previous, next); put a "
              "HitCrossing on the input where a breakpoint must be hit exactly. NaN in gives "
              "NaN out. Simulink's names: previous = 'Flat', next = 'Above', linear = 'Linear "
              "point-slope'. Simulink's default extrapolation is 'Linear'; here it is 'clip', "
              "which keeps the output within the table's values; Simulink greys out linear "
              "extrapolation for Flat, Nearest and Above, and here it is refused for them. "
              "Simulink's 'Cubic spline' extrapolation (the end cubic continued) is not "
              "offered: 'linear' with 'cubic' is Simulink's 'Linear', the end slope continued. "
              "The interval search starts from the element's previous interval (scratch): "
              "O(1) for a smooth input, O(log n) after a jump; the answer does not depend on "
              "where it starts."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd x = p.require<Eigen::VectorXd>("breakpoints");
      Eigen::VectorXd y = p.require<Eigen::VectorXd>("table");
      const auto interpolation =
          static_cast<LookupTable1D::Interpolation>(interp::choose(
              "interpolation", p.get<std::string>("interpolation"),
              {"linear", "nearest", "previous", "next", "cubic"}));
      const auto extrapolation = static_cast<LookupTable1D::Extrapolation>(
          interp::choose("extrapolation", p.get<std::string>("extrapolation"), {"clip", "linear"}));
      return std::make_unique<LookupTable1D>(id, std::move(x), std::move(y), interpolation,
                                             extrapolation);
    }};

struct LookupTable1D::Scratch final : engine::BlockScratch {
  std::vector<int> hint;  // per element: the interval found last
};

LookupTable1D::LookupTable1D(std::string id, Eigen::VectorXd breakpoints, Eigen::VectorXd table,
                             Interpolation interpolation, Extrapolation extrapolation)
    : Block(std::move(id), "LookupTable1D"),
      x_(std::move(breakpoints)),
      y_(std::move(table)),
      interpolation_(interpolation),
      extrapolation_(extrapolation) {
  interp::check_strictly_increasing("breakpoints", x_);
  if (y_.size() != x_.size())
    throw engine::ParameterError("table", "expected as many values as breakpoints (" +
                                              std::to_string(x_.size()) + "), got " +
                                              std::to_string(y_.size()));
  checks::finite("table", Eigen::MatrixXd(y_));
  if (extrapolation_ == Extrapolation::kLinear && interpolation_ != Interpolation::kLinear &&
      interpolation_ != Interpolation::kCubic)
    throw engine::ParameterError(
        "extrapolation", "expected 'clip' with interpolation 'nearest', 'previous' or 'next' "
                         "(they hold the end values; 'linear' extrapolates linear and cubic "
                         "interpolation only), got 'linear'");
  const Eigen::Index n = x_.size();
  slope_ = (y_.tail(n - 1) - y_.head(n - 1)).cwiseQuotient(x_.tail(n - 1) - x_.head(n - 1));
  slope_first_ = slope_[0];
  slope_last_ = slope_[n - 2];
  if (interpolation_ == Interpolation::kCubic) {
    spline_ = interp::CubicSpline(x_, y_);
    slope_first_ = spline_.slope(0, x_[0], 0);
    slope_last_ = spline_.slope(static_cast<int>(n) - 2, x_[n - 1], 0);
  }
  in_ = declare_input("in", engine::Shape::inherited(), "", "u");
  declare_output("out", engine::Shape::inherited(), &LookupTable1D::calc_y, {in_}, "",
                 "y = f(u)", "as in");
}

double LookupTable1D::lookup(double v, int& hint) const {
  const Eigen::Index n = x_.size();
  if (std::isnan(v))
    return std::numeric_limits<double>::quiet_NaN();
  // Outside the breakpoints (the ends themselves are inside: their table values exactly).
  if (v < x_[0] || v > x_[n - 1]) {
    const bool below = v < x_[0];
    if (extrapolation_ == Extrapolation::kClip)
      return below ? y_[0] : y_[n - 1];
    if (interpolation_ == Interpolation::kCubic)
      return below ? y_[0] + slope_first_ * (v - x_[0]) : y_[n - 1] + slope_last_ * (v - x_[n - 1]);
    const Eigen::Index i = below ? 0 : n - 2;
    hint = static_cast<int>(i);
    return slope_[i] * (v - x_[i]) + y_[i];
  }
  const int i = interp::find_interval(std::span<const double>(x_.data(), size_t(n)), v, hint);
  hint = i;
  switch (interpolation_) {
    case Interpolation::kLinear:
      if (v == x_[i + 1])
        return y_[i + 1];  // the last breakpoint
      return slope_[i] * (v - x_[i]) + y_[i];
    case Interpolation::kNearest:
      return v < 0.5 * (x_[i] + x_[i + 1]) ? y_[i] : y_[i + 1];
    case Interpolation::kPrevious:
      return v >= x_[i + 1] ? y_[i + 1] : y_[i];
    case Interpolation::kNext:
      return v <= x_[i] ? y_[i] : y_[i + 1];
    case Interpolation::kCubic:
      if (v == x_[i + 1])
        return y_[i + 1];
      return spline_.value(i, v, 0);
  }
  return 0.0;
}

std::unique_ptr<engine::BlockScratch> LookupTable1D::make_scratch() const {
  return std::make_unique<Scratch>();
}

void LookupTable1D::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u = ev.input(in_);
  std::vector<int>& hint = ev.scratch<Scratch>().hint;
  // Sized at the first evaluation (the initial output, before the first step); the hints
  // only say where each search starts, so one left by an earlier run changes no result.
  if (hint.size() != static_cast<std::size_t>(u.size()))
    hint.assign(static_cast<std::size_t>(u.size()), 0);
  for (Eigen::Index k = 0; k < u.size(); ++k) y[k] = lookup(u[k], hint[k]);
}

double LookupTable1D::slope_at(double v, int& interval) const {
  const Eigen::Index n = x_.size();
  interval = -1;
  if (std::isnan(v))
    return 0.0;
  if (v < x_[0] || v > x_[n - 1]) {
    const bool below = v < x_[0];
    if (extrapolation_ == Extrapolation::kClip)
      return 0.0;
    if (interpolation_ == Interpolation::kCubic)
      return below ? slope_first_ : slope_last_;
    return slope_[below ? 0 : n - 2];
  }
  const int i = interp::find_interval(std::span<const double>(x_.data(), size_t(n)), v, 0);
  interval = i;
  switch (interpolation_) {
    case Interpolation::kLinear:
      return slope_[i];
    case Interpolation::kCubic:
      return spline_.slope(i, v, 0);
    default:
      return 0.0;  // piecewise constant
  }
}

bool LookupTable1D::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                    engine::JacobianSink& J) const {
  const auto u = ev.input(in_);
  int interval = 0;
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    const double s = slope_at(u[k], interval);
    if (s != 0.0)
      J.input(static_cast<int>(k), in_, static_cast<int>(k), s);
  }
  return true;
}

std::string LookupTable1D::nondifferentiable(const engine::Eval& ev) const {
  const auto u = ev.input(in_);
  const Eigen::Index n = x_.size();
  const bool clip = extrapolation_ == Extrapolation::kClip;
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    const double v = u[k];
    const std::string what = u.size() == 1 ? "input" : "input element " + std::to_string(k + 1);
    int interval = 0;
    const double s = slope_at(v, interval);
    if (interpolation_ == Interpolation::kNearest) {
      if (interval >= 0 && v == 0.5 * (x_[interval] + x_[interval + 1]))
        return what + " at the midpoint " + checks::num(v) +
               " of two breakpoints, where the nearest value jumps: the upper value (slope 0) "
               "is taken";
      continue;
    }
    for (Eigen::Index b = 0; b < n; ++b) {
      if (v != x_[b])
        continue;
      const bool end = b == 0 || b == n - 1;
      const std::string at =
          what + " on breakpoint " + std::to_string(b + 1) + " (" + checks::num(v) + ")";
      switch (interpolation_) {
        case Interpolation::kLinear:
        case Interpolation::kCubic:
          if (end ? clip : interpolation_ == Interpolation::kLinear)
            return at + ", where the table has a kink: the slope of the segment " +
                   (b == n - 1 ? "below" : "above") + " (" + checks::num(s) + ") is taken";
          break;
        case Interpolation::kPrevious:
          if (b > 0)
            return at + ", where the previous value jumps: the value above (slope 0) is taken";
          break;
        case Interpolation::kNext:
          if (b < n - 1)
            return at + ", where the next value jumps: the value below (slope 0) is taken";
          break;
        default:
          break;
      }
    }
  }
  return "";
}

}  // namespace blocks
