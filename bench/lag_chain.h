#pragma once
// The lag-chain diagram shared by bench_engine and bench_jacobian:
//   x_0 = sin(t),   x_i' = k (x_{i-1} - x_i),   i = 1..stages
// as blocks: Sine "src" + stages x (Sum "e<i>" "+-", Gain "k<i>", Integrator "x<i>", x0 = 0)
// = 1 + 3 stages blocks. With ring = true, e1 is "+-+" and also sees x<stages> (x_1' depends on
// x_n: band width n - 1). The caller sets the run settings and the logs.

#include <memory>
#include <string>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "blocks/sources/sine.h"
#include "engine/model/diagram.h"

namespace bench {

inline std::shared_ptr<engine::Diagram> lag_chain(int stages, double k, bool ring = false) {
  auto d = std::make_shared<engine::Diagram>("lag_chain");
  d->add(std::make_unique<blocks::Sine>("src", 1.0, 1.0, 0.0, 0.0));
  std::string prev = "src.out";
  for (int i = 1; i <= stages; ++i) {
    const std::string n = std::to_string(i);
    d->add(std::make_unique<blocks::Sum>("e" + n, ring && i == 1 ? "+-+" : "+-"));
    d->add(std::make_unique<blocks::Gain>("k" + n, k));
    d->add(std::make_unique<blocks::Integrator>("x" + n, Eigen::VectorXd::Zero(1)));
    d->connect(prev, "e" + n + ".in1");
    d->connect("x" + n + ".out", "e" + n + ".in2");
    d->connect("e" + n + ".out", "k" + n + ".in");
    d->connect("k" + n + ".out", "x" + n + ".in");
    prev = "x" + n + ".out";
  }
  if (ring) d->connect(prev, "e1.in3");
  return d;
}

/// The address of the chain's last state, "x<stages>.out".
inline std::string lag_chain_last(int stages) { return "x" + std::to_string(stages) + ".out"; }

}  // namespace bench
