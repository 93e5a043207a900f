#include "blocks/math/unwrap.h"

#include <cmath>
#include <numbers>

#include "engine/model/eval.h"

namespace blocks {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

Unwrap::Unwrap(std::string id) : Block(std::move(id), "Unwrap") {
  in_ = declare_input("in", engine::Shape::inherited(), "rad");
  out_ = declare_output("out", engine::Shape::inherited(), &Unwrap::calc_y, {in_}, "rad");
  turns_ = declare_mode("k", engine::SizeRule::like(in_), 0.0);
  u_last_ = declare_mode("u_last", engine::SizeRule::like(in_), 0.0);
  primed_ = declare_mode("primed", engine::SizeRule::fixed(1), 0.0);
}

void Unwrap::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto u = ev.input(in_);
  if (ev.memory(primed_)[0] == 0.0) {
    y = u;  // before the first major step
    return;
  }
  const auto k = ev.memory(turns_);
  const auto u_last = ev.memory(u_last_);
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double j = std::round((u[i] - u_last[i]) / kTwoPi);  // wraps since the major step
    y[i] = u[i] + kTwoPi * (k[i] - j);
  }
}

bool Unwrap::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  // Bookkeeping only: folding j into k and moving u_last to u leaves y unchanged at this
  // instant, so it is not reported as a change (a change restarts the solver).
  const auto u = ev.input(in_);
  auto k = m.memory(turns_);
  auto u_last = m.memory(u_last_);
  auto primed = m.memory(primed_);
  if (primed[0] == 0.0) {
    u_last = u;  // t0: y = u + 2π·0 either way
    primed[0] = 1.0;
    return false;
  }
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    k[i] -= std::round((u[i] - u_last[i]) / kTwoPi);
    u_last[i] = u[i];
  }
  return false;
}

}  // namespace blocks
