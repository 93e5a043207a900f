#include "blocks/lookup/repeating_sequence.h"

#include <cmath>
#include <span>

#include "blocks/lookup/interp.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kRepeatingSequenceRegistration{
    {.type = "RepeatingSequence",
     .category = "sources",
     .summary = "Periodic piecewise-linear signal through (times, values)",
     .params = {{"times", "vector", "[0 2]", "s",
                 "time points within a period, strictly increasing; period = last - first", "",
                 "strictly increasing, >= 2 values"},
                {"values", "vector", "[0 2]", "-", "output at each time point", "", "finite"}},
     .equation = "P = times[n] - times[1]; tau = mod(t, P) + times[1]; y = values[i] + (tau - "
                 "times[i]) (values[i+1] - values[i]) / (times[i+1] - times[i]) for times[i] <= "
                 "tau < times[i+1]",
     .reference = "",
     .notes = "No states; memory 'period' and 'segment' (what the output reads) set from t at the "
              "first major step, then switched at major steps only, when the zero crossing t - t_next at the next time point "
              "fires: no step of a variable-step solver straddles a kink or the jump back to "
              "values[1] at a period's end; a fixed-step solver (rk4, euler) switches at the "
              "first step end at or after the point, as Simulink's fixed-step solvers (put the "
              "points on the step grid to hit them). Each period starts at t = k P with values[1] (times are measured "
              "from the period's start, as Simulink), so values[n] is reached only as a limit "
              "when it differs from values[1]. Times must be strictly increasing (as Simulink's "
              "Time values); a jump within the period is written as a steep segment. The "
              "default is Simulink's: a sawtooth from 0 to 2 with period 2 s."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd t = p.get<Eigen::VectorXd>("times");
      Eigen::VectorXd v = p.get<Eigen::VectorXd>("values");
      return std::make_unique<RepeatingSequence>(id, std::move(t), std::move(v));
    }};

RepeatingSequence::RepeatingSequence(std::string id, Eigen::VectorXd times,
                                     Eigen::VectorXd values)
    : Block(std::move(id), "RepeatingSequence"), y_(std::move(values)) {
  interp::check_strictly_increasing("times", times);
  if (y_.size() != times.size())
    throw engine::ParameterError("values", "expected as many values as times (" +
                                               std::to_string(times.size()) + "), got " +
                                               std::to_string(y_.size()));
  checks::finite("values", Eigen::MatrixXd(y_));
  const Eigen::Index n = times.size();
  tau_ = times.array() - times[0];
  period_ = tau_[n - 1];
  if (!(period_ > 0.0) || !std::isfinite(period_))
    throw engine::ParameterError("times", "expected a finite period times[n] - times[1] > 0, got " +
                                              checks::num(period_));
  slope_ = (y_.tail(n - 1) - y_.head(n - 1)).cwiseQuotient(tau_.tail(n - 1) - tau_.head(n - 1));
  declare_output("out", engine::Shape::scalar(), &RepeatingSequence::calc_y,
                 engine::kNoFeedthrough, "-", "y");
  period_index_ = declare_mode("period", engine::SizeRule::fixed(1), 0.0);
  segment_ = declare_mode("segment", engine::SizeRule::fixed(1), 0.0);
  started_ = declare_mode("started", engine::SizeRule::fixed(1), 0.0);
  next_point_ = declare_zero_crossing("t - t_next", engine::SizeRule::fixed(1));
}

double RepeatingSequence::start(double k, int i) const { return k * period_ + tau_[i]; }

void RepeatingSequence::locate(double t, double& k, int& i) const {
  k = std::floor(t / period_);
  double tau = t - k * period_;
  if (tau >= period_) {  // rounding of t / P just below an integer
    k += 1.0;
    tau = t - k * period_;
  }
  const int n = static_cast<int>(tau_.size());
  i = interp::find_interval(std::span<const double>(tau_.data(), size_t(n)), tau, 0);
  if (tau < 0.0)
    i = 0;
}

void RepeatingSequence::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  // The segment from memory, never from t: between major steps the output stays on one line.
  const double k = ev.memory(period_index_)[0];
  const int i = static_cast<int>(ev.memory(segment_)[0]);
  y[0] = y_[i] + slope_[i] * (ev.t() - start(k, i));
}

void RepeatingSequence::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  const double k = ev.memory(period_index_)[0];
  const int i = static_cast<int>(ev.memory(segment_)[0]);
  g[0] = ev.t() - start(k, i + 1);
}

bool RepeatingSequence::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  auto k_mem = m.memory(period_index_);
  auto i_mem = m.memory(segment_);
  auto started = m.memory(started_);
  double k = 0.0;
  int i = 0;
  locate(ev.t(), k, i);
  const double k_now = k_mem[0];
  const int i_now = static_cast<int>(i_mem[0]);
  if (started[0] != 0.0) {
    // Time only moves forward within a run: never back to an earlier segment because t is a
    // rounding error short of a point, and a located crossing counts even then.
    const bool behind = k < k_now || (k == k_now && i <= i_now);
    if (behind) {
      k = k_now;
      i = i_now;
      if (ev.zero_crossing_fired(next_point_) > 0 && ++i == static_cast<int>(tau_.size()) - 1) {
        i = 0;
        k += 1.0;
      }
    }
  }
  started[0] = 1.0;  // bookkeeping: read by nothing but this function
  if (k == k_now && i == i_now)
    return false;
  k_mem[0] = k;
  i_mem[0] = static_cast<double>(i);
  return true;
}

bool RepeatingSequence::output_jacobian(engine::OutputPort, const engine::Eval&,
                                        engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks
