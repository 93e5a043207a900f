#include "blocks/continuous/derivative.h"

#include <algorithm>
#include <cmath>

#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDerivativeRegistration{
    {.type = "Derivative",
     .category = "continuous",
     .summary = "Numerical derivative du/dt (secant from the last major step)",
     .ports = {},
     .params = {},
     .equation = "y = (u - u_k)/(t - t_k); at t_k: (u_k - u_{k-1})/(t_k - t_{k-1}); 0 at t0",
     .reference = "",
     .notes = "Memory holds the inputs and times of the last two major steps. Depends on "
              "the solver's steps, lags about half a step, amplifies noise and spikes at "
              "discontinuities; prefer an analytic or filtered derivative. Feeds through."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Derivative>(id);
    }};
namespace {

// t is past t_k by more than rounding.
bool after(double t, double t_k) {
  return t - t_k > 1e-12 * std::max(1.0, std::abs(t));
}

}  // namespace

Derivative::Derivative(std::string id) : Block(std::move(id), "Derivative") {
  in_ = declare_input("in", engine::Shape::inherited(), "[u]", "u");
  declare_output("out", engine::Shape::inherited(), &Derivative::calc_y, {in_}, "[u]/s",
                 "du/dt, shape of in");
  u_prev_ = declare_mode("u_prev", engine::SizeRule::like(in_), 0.0);  // u_{k-1}
  u_last_ = declare_mode("u_last", engine::SizeRule::like(in_), 0.0);  // u_k
  times_ = declare_mode("times", engine::SizeRule::fixed(2), 0.0);     // t_{k-1}, t_k
  count_ = declare_mode("count", engine::SizeRule::fixed(1), 0.0);
}

void Derivative::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const double count = ev.memory(count_)[0];
  const auto times = ev.memory(times_);
  const double t = ev.t();
  if (count >= 1 && after(t, times[1]))
    y = (ev.input(in_) - ev.memory(u_last_)) / (t - times[1]);
  else if (count >= 2 && after(t, times[0]))
    y = (ev.input(in_) - ev.memory(u_prev_)) / (t - times[0]);
  else
    y.setZero();
}

bool Derivative::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  auto count = m.memory(count_);
  auto times = m.memory(times_);
  auto u_last = m.memory(u_last_);
  const auto u = ev.input(in_);
  const double t = ev.t();
  if (count[0] >= 1 && !after(t, times[1])) {
    u_last = u;  // the same instant again (outputs re-settling): keep the newest input
    return false;
  }
  m.memory(u_prev_) = u_last;
  u_last = u;
  times[0] = times[1];
  times[1] = t;
  count[0] = std::min(count[0] + 1.0, 2.0);
  return false;  // y at t is the same secant before and after the shift
}

}  // namespace blocks
