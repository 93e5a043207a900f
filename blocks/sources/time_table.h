#pragma once
/// TimeTable: the output of TimeSeries and FromFile, a signal given at times t[0] < ... <
/// t[n-1] (one row of values per time, one column per output element), interpolated between
/// them and extrapolated outside [t[0], t[n-1]].
///
///   linear   y = v[i] + (v[i+1] - v[i]) / (t[i+1] - t[i]) * (t - t[i])   t[i] <= t < t[i+1]
///   zoh      y = v[i]                                                     t[i] <= t < t[i+1]
///   cubic    the not-a-knot cubic spline through the points (blocks/lookup/interp.h)
/// and outside the data (`extrapolation`):
///   hold     the first / last row
///   linear   the first / last segment continued (cubic: the tangent at the end)
///   zero     0
///   error    the run stops with an error naming the block and the time
///
/// Memory "interval" (the index i above; -1 before t[0], n-1 from t[n-1] on) is the only
/// thing that selects the piece, and it changes only at major steps: the zero crossing
/// g = t - t[i+1] locates every breakpoint, so no solver step straddles one and with zoh (or
/// zero) the jump happens at the located major step, as Step's. The output is therefore
/// right-continuous: at a jump it takes the value after it (with zero, y(t[n-1]) = 0).
/// Time only increases, so the interval never decreases within a run. No inputs.

#include <string>

#include <Eigen/Core>

#include "blocks/lookup/interp.h"
#include "engine/model/block.h"

namespace blocks {

class TimeTable final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  enum class Interpolation { kLinear, kZoh, kCubic };
  enum class Extrapolation { kHold, kLinear, kZero, kError };

  /// `t`: >= 2 finite, strictly increasing; `values`: t.size() rows (a vector of t.size()
  /// elements is one column); finite. `t_name`, `values_name`: the parameters named in
  /// messages. zoh with linear extrapolation is refused (a step signal has no slope).
  TimeTable(std::string id, std::string type, Eigen::VectorXd t, Eigen::MatrixXd values,
            Interpolation interpolation, Extrapolation extrapolation,
            const std::string& t_name = "t", const std::string& values_name = "values");

  /// "linear" | "zoh" | "cubic"; ParameterError("interpolation") listing them otherwise.
  static Interpolation interpolation_of(const std::string& text);
  /// "hold" | "linear" | "zero" | "error"; ParameterError("extrapolation") otherwise.
  static Extrapolation extrapolation_of(const std::string& text);

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

  /// The interval of time `t`: -1 before t[0], n-1 from t[n-1] on, else i with
  /// t[i] <= t < t[i+1] (searched from `hint`).
  int interval_of(double t, int hint) const;
  /// Output element j at time t in interval k (what the output computes from its memory).
  double value(int k, double t, int j) const;

  const Eigen::VectorXd& times() const { return t_; }
  const Eigen::MatrixXd& values() const { return v_; }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  double line(int i, double t, int j) const;

  Eigen::VectorXd t_;
  Eigen::MatrixXd v_;
  Interpolation interp_;
  Extrapolation extrap_;
  interp::CubicSpline spline_;  // cubic only
  engine::ModeSlot interval_;
  engine::ZeroCrossingSlot next_;
};

namespace time_table {
/// The parameter rows TimeSeries and FromFile share (interpolation, extrapolation).
extern const char* const kInterpolationChoices;
extern const char* const kExtrapolationChoices;
extern const char* const kNotes;
/// A number in messages (shortest round-trip text).
std::string text_of(double v);
}  // namespace time_table

}  // namespace blocks
