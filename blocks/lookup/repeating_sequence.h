#pragma once
/// RepeatingSequence: a periodic piecewise-linear signal through (times[k], values[k])
/// (Simulink's Repeating Sequence).
///
///   period P = times[n-1] - times[0];  tau = (t mod P) + times[0]
///   y(t) = values[i] + (tau - times[i]) (values[i+1] - values[i]) / (times[i+1] - times[i])
///          for times[i] <= tau < times[i+1]
///
/// The times are measured from the start of each period, so the first period starts at t = 0
/// with values[0] whatever times[0] is; values[n-1] is reached only as a limit (at t = P the
/// next period starts again at values[0]).
///
/// Memory "period" (the number of whole periods before t) and "segment" (i) are what the
/// output reads; set from t at the run's first major step, they change only at major steps,
/// when the zero crossing g = t - t_next of the next point's time fires, so no step of a
/// variable-step solver straddles a kink or the jump at a period's end (a fixed-step solver
/// switches at the first step end at or after the point). No inputs, continuous sample time.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class RepeatingSequence final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// times: >= 2, finite, strictly increasing; values: as many finite values.
  RepeatingSequence(std::string id, Eigen::VectorXd times, Eigen::VectorXd values);

  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  // Start time of segment i of period k (i = n-1: the next period's start).
  double start(double k, int i) const;
  // The (period, segment) that holds t.
  void locate(double t, double& k, int& i) const;

  Eigen::VectorXd tau_;    // times - times[0]: offsets within a period
  Eigen::VectorXd y_;
  Eigen::VectorXd slope_;  // per segment
  double period_ = 0.0;
  engine::ModeSlot period_index_, segment_, started_;
  engine::ZeroCrossingSlot next_point_;
};

}  // namespace blocks
