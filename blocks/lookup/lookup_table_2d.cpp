#include "blocks/lookup/lookup_table_2d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "blocks/lookup/interp.h"
#include "blocks/math/checks.h"
#include "blocks/math/elementwise.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kLookupTable2DRegistration{
    {.type = "LookupTable2D",
     .category = "lookup",
     .summary = "y = f(u1, u2) interpolated in a 2-D table, element-wise",
     .params = {{"row_breakpoints", "vector", "", "-",
                 "values r_i of in1, strictly increasing (one per table row)", "[0 1]",
                 "strictly increasing, >= 2 values"},
                {"column_breakpoints", "vector", "", "-",
                 "values c_j of in2, strictly increasing (one per table column)", "[0 1 2]",
                 "strictly increasing, >= 2 values"},
                {"table", "matrix", "", "-",
                 "values T(i, j) at (r_i, c_j): rows x columns, e.g. [1 2 3; 4 5 6]",
                 "[0 1 2; 1 2 3]", "finite"},
                {"interpolation", "string", "linear", "-",
                 "'linear' (bilinear) or 'nearest' (a tie goes to the upper point)", "",
                 "linear|nearest"},
                {"extrapolation", "string", "clip", "-",
                 "outside the breakpoints: 'clip' (each input held at its end breakpoint) or "
                 "'linear' (linear interpolation only)",
                 "", "clip|linear"}},
     .equation = "linear: y = (1-b) ((1-a) T(i,j) + a T(i+1,j)) + b ((1-a) T(i,j+1) + a "
                 "T(i+1,j+1)) with a = (u1 - r_i) / (r_{i+1} - r_i), b = (u2 - c_j) / (c_{j+1} "
                 "- c_j), r_i <= u1 < r_{i+1}, c_j <= u2 < c_{j+1}; nearest: T at the closest "
                 "(r_i, c_j), per input (the upper point at a midpoint). Outside: clip: a and b "
                 "held in [0, 1] of the end cells; linear: a, b beyond [0, 1]",
     .reference = "",
     .notes = "Stateless; out feeds through from in1 and in2; element-wise when in1 and in2 "
              "have the same size, a scalar being expanded. At a grid point the output is its "
              "table value exactly. No zero crossings, as Simulink's lookup tables (a "
              "variable-step solver is not told where the slope changes or the output jumps). "
              "NaN in gives NaN out. Simulink's default extrapolation is 'Linear'; here it is "
              "'clip'; linear extrapolation with nearest interpolation is refused (Simulink "
              "greys it out). The interval searches start from each element's previous "
              "intervals (scratch): O(1) for smooth inputs, O(log n) after a jump."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd r = p.require<Eigen::VectorXd>("row_breakpoints");
      Eigen::VectorXd c = p.require<Eigen::VectorXd>("column_breakpoints");
      Eigen::MatrixXd t = p.require<Eigen::MatrixXd>("table");
      const auto interpolation = static_cast<LookupTable2D::Interpolation>(interp::choose(
          "interpolation", p.get<std::string>("interpolation"), {"linear", "nearest"}));
      const auto extrapolation = static_cast<LookupTable2D::Extrapolation>(
          interp::choose("extrapolation", p.get<std::string>("extrapolation"), {"clip", "linear"}));
      return std::make_unique<LookupTable2D>(id, std::move(r), std::move(c), std::move(t),
                                             interpolation, extrapolation);
    }};

struct LookupTable2D::Scratch final : engine::BlockScratch {
  std::vector<int> hint;  // per element: the row interval and the column interval found last
};

LookupTable2D::LookupTable2D(std::string id, Eigen::VectorXd row_breakpoints,
                             Eigen::VectorXd column_breakpoints, Eigen::MatrixXd table,
                             Interpolation interpolation, Extrapolation extrapolation)
    : Block(std::move(id), "LookupTable2D"),
      r_(std::move(row_breakpoints)),
      c_(std::move(column_breakpoints)),
      t_(std::move(table)),
      interpolation_(interpolation),
      extrapolation_(extrapolation) {
  interp::check_strictly_increasing("row_breakpoints", r_);
  interp::check_strictly_increasing("column_breakpoints", c_);
  if (t_.rows() != r_.size() || t_.cols() != c_.size())
    throw engine::ParameterError(
        "table", "expected a " + std::to_string(r_.size()) + "x" + std::to_string(c_.size()) +
                     " matrix (" + std::to_string(r_.size()) + " row_breakpoints x " +
                     std::to_string(c_.size()) + " column_breakpoints), got " +
                     std::to_string(t_.rows()) + "x" + std::to_string(t_.cols()));
  checks::finite("table", t_);
  if (extrapolation_ == Extrapolation::kLinear && interpolation_ != Interpolation::kLinear)
    throw engine::ParameterError("extrapolation",
                                 "expected 'clip' with interpolation 'nearest' (it holds the end "
                                 "values; 'linear' extrapolates linear interpolation only), got "
                                 "'linear'");
  in1_ = declare_input("in1", engine::Shape::inherited(), "", "u1, looked up in row_breakpoints");
  in2_ = declare_input("in2", engine::Shape::inherited(), "",
                       "u2, looked up in column_breakpoints");
  out_ = declare_output("out", engine::Shape::inherited(), &LookupTable2D::calc_y, {in1_, in2_},
                        "", "y = f(u1, u2)", "as in1 / in2");
}

void LookupTable2D::infer_sizes(engine::SizeContext& ctx) const {
  infer_elementwise(*this, ctx, out_);
}

namespace {

// Interval of v in x and its fraction within it; clip holds the fraction in [0, 1].
struct LookupTable2DAxis {
  int i;
  double a;
};

LookupTable2DAxis lookup_table_2d_axis(const Eigen::VectorXd& x, double v, int& hint, bool clip,
                                       bool nearest) {
  const int n = static_cast<int>(x.size());
  const int i = interp::find_interval(std::span<const double>(x.data(), size_t(n)), v, hint);
  hint = i;
  if (nearest) {
    // 0 or 1: the closer end of the interval (the upper one at the midpoint or beyond).
    return {i, v < 0.5 * (x[i] + x[i + 1]) ? 0.0 : 1.0};
  }
  if (v <= x[0])
    return {0, clip ? 0.0 : (v - x[0]) / (x[1] - x[0])};
  if (v >= x[n - 1])
    return {n - 2, clip ? 1.0 : (v - x[n - 2]) / (x[n - 1] - x[n - 2])};
  return {i, (v - x[i]) / (x[i + 1] - x[i])};
}

}  // namespace

double LookupTable2D::lookup(double v1, double v2, int& row_hint, int& column_hint) const {
  if (std::isnan(v1) || std::isnan(v2))
    return std::numeric_limits<double>::quiet_NaN();
  const bool clip = extrapolation_ == Extrapolation::kClip;
  const bool nearest = interpolation_ == Interpolation::kNearest;
  const auto [i, a] = lookup_table_2d_axis(r_, v1, row_hint, clip, nearest);
  const auto [j, b] = lookup_table_2d_axis(c_, v2, column_hint, clip, nearest);
  if (nearest)
    return t_(i + (a != 0.0), j + (b != 0.0));
  // Weights (1 - a, a) are (1, 0) or (0, 1) exactly at a grid point: its value exactly.
  const double lo = (1.0 - a) * t_(i, j) + a * t_(i + 1, j);
  const double hi = (1.0 - a) * t_(i, j + 1) + a * t_(i + 1, j + 1);
  return (1.0 - b) * lo + b * hi;
}

std::unique_ptr<engine::BlockScratch> LookupTable2D::make_scratch() const {
  return std::make_unique<Scratch>();
}

void LookupTable2D::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u1 = ev.input(in1_);
  const auto u2 = ev.input(in2_);
  std::vector<int>& hint = ev.scratch<Scratch>().hint;
  // Sized at the first evaluation (the initial output, before the first step); the hints
  // only say where each search starts, so hints left by an earlier run change no result.
  if (hint.size() != 2 * static_cast<std::size_t>(y.size()))
    hint.assign(2 * static_cast<std::size_t>(y.size()), 0);
  for (Eigen::Index k = 0; k < y.size(); ++k)
    y[k] = lookup(expand(u1, k), expand(u2, k), hint[2 * k], hint[2 * k + 1]);
}

namespace {

// d a / d v of lookup_table_2d_axis (linear interpolation).
double axis_slope(const Eigen::VectorXd& x, double v, bool clip) {
  const Eigen::Index n = x.size();
  if (v <= x[0])
    return clip ? 0.0 : 1.0 / (x[1] - x[0]);
  if (v >= x[n - 1])
    return clip ? 0.0 : 1.0 / (x[n - 1] - x[n - 2]);
  int hint = 0;
  const int i = interp::find_interval(std::span<const double>(x.data(), size_t(n)), v, hint);
  return 1.0 / (x[i + 1] - x[i]);
}

}  // namespace

bool LookupTable2D::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                    engine::JacobianSink& J) const {
  if (interpolation_ == Interpolation::kNearest)
    return true;  // piecewise constant
  const auto u1 = ev.input(in1_);
  const auto u2 = ev.input(in2_);
  const bool clip = extrapolation_ == Extrapolation::kClip;
  const int ny = ev.output_shape(out_).size();
  for (int k = 0; k < ny; ++k) {
    const double v1 = expand(u1, k), v2 = expand(u2, k);
    if (std::isnan(v1) || std::isnan(v2))
      continue;
    int rh = 0, ch = 0;
    const auto [i, a] = lookup_table_2d_axis(r_, v1, rh, clip, false);
    const auto [j, b] = lookup_table_2d_axis(c_, v2, ch, clip, false);
    const double lo = (1.0 - a) * t_(i, j) + a * t_(i + 1, j);
    const double hi = (1.0 - a) * t_(i, j + 1) + a * t_(i + 1, j + 1);
    const double d1 = axis_slope(r_, v1, clip) * ((1.0 - b) * (t_(i + 1, j) - t_(i, j)) +
                                                  b * (t_(i + 1, j + 1) - t_(i, j + 1)));
    const double d2 = axis_slope(c_, v2, clip) * (hi - lo);
    J.input(k, in1_, u1.size() == 1 ? 0 : k, d1);
    J.input(k, in2_, u2.size() == 1 ? 0 : k, d2);
  }
  return true;
}

std::string LookupTable2D::nondifferentiable(const engine::Eval& ev) const {
  const auto u1 = ev.input(in1_);
  const auto u2 = ev.input(in2_);
  const bool clip = extrapolation_ == Extrapolation::kClip;
  const int ny = ev.output_shape(out_).size();
  const auto on_kink = [&](const Eigen::VectorXd& x, double v) {
    for (Eigen::Index b = 0; b < x.size(); ++b) {
      const bool end = b == 0 || b == x.size() - 1;
      if (v == x[b] && (!end || clip))
        return static_cast<int>(b);
    }
    return -1;
  };
  for (int k = 0; k < ny; ++k) {
    for (int axis = 0; axis < 2; ++axis) {
      const double v = expand(axis == 0 ? u1 : u2, k);
      const Eigen::VectorXd& x = axis == 0 ? r_ : c_;
      const std::string what = std::string(axis == 0 ? "in1" : "in2") +
                               (ny == 1 ? "" : " element " + std::to_string(k + 1));
      if (interpolation_ == Interpolation::kNearest) {
        int hint = 0;
        const int i =
            interp::find_interval(std::span<const double>(x.data(), size_t(x.size())), v, hint);
        if (v == 0.5 * (x[i] + x[i + 1]))
          return what + " at the midpoint " + checks::num(v) +
                 " of two breakpoints, where the nearest value jumps: the upper value (slope 0) "
                 "is taken";
        continue;
      }
      const int b = on_kink(x, v);
      if (b >= 0)
        return what + " on breakpoint " + std::to_string(b + 1) + " (" + checks::num(v) +
               "), where the table has a kink: " +
               (b == 0 || b == x.size() - 1 ? std::string("the clipped side (slope 0)")
                                            : std::string("the slope of the cell above")) +
               " is taken";
    }
  }
  return "";
}

}  // namespace blocks
