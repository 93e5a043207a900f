#include "blocks/math/unwrap.h"

#include <cmath>
#include <numbers>

#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kUnwrapRegistration{
    {.type = "Unwrap",
     .category = "math",
     .summary = "Continuous angle from a wrapped one",
     .ports = {},
     .params = {},
     .equation = "y = u + 2 pi k, k updated at major steps when u jumps by more than pi",
     .reference = "",
     .notes = "Memory k, u_last, primed. Assumes the true change between major steps is "
              "below pi (limit max_step). Minor steps apply the same correction relative to "
              "u_last, so the output is continuous within a step. Feeds through."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Unwrap>(id);
    }};
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

}  // namespace

Unwrap::Unwrap(std::string id) : Block(std::move(id), "Unwrap") {
  in_ = declare_input("in", engine::Shape::inherited(), "rad", "wrapped angle");
  out_ = declare_output("out", engine::Shape::inherited(), &Unwrap::calc_y, {in_}, "rad",
                        "unwrapped angle", "as in");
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

bool Unwrap::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                             engine::JacobianSink& J) const {
  for (int k = 0; k < ev.input_size(in_); ++k) J.input(k, in_, k, 1.0);
  return true;
}

}  // namespace blocks
