// Tests of the discrete blocks (blocks/discrete/): UnitDelay, ZeroOrderHold,
// DiscreteIntegrator.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/discrete/discrete_integrator.h"
#include "blocks/discrete/unit_delay.h"
#include "blocks/discrete/zero_order_hold.h"
#include "blocks/register_all.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

namespace {

using Strings = std::vector<std::string>;
using engine::Shape;

}  // namespace

TEST_CASE("UnitDelay: y[k] = x[k], x[k+1] = u[k], no feedthrough") {
  blocks::UnitDelay block("z", tests::vec({-1.0}), 0.1, 0.05);
  CHECK(block.sample_time().is_discrete());
  CHECK(block.sample_time().period == 0.1);
  CHECK(block.sample_time().offset == 0.05);
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in"});
  CHECK(h.output_names() == Strings{"out"});
  CHECK_FALSE(h.feeds_through("in", "out"));
  h.set_sample_hit(true).set("in", 3.0);
  CHECK(h.eval_scalar("out") == -1.0);  // x0
  CHECK_NEAR(h.update_discrete(), tests::vec({3.0}), tests::kExact);
  h.set("in", 5.0);
  CHECK(h.eval_scalar("out") == 3.0);  // the previous sample
}

TEST_CASE("UnitDelay: a scalar x0 is broadcast to a 3-vector input") {
  auto block = tests::make_block("UnitDelay", {{"period", "0.5"}});  // default x0 = 0, offset = 0
  CHECK(block->sample_time().offset == 0.0);
  tests::BlockHarness h(*block);
  h.set("in", {1.0, 2.0, 3.0});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, 0.0, 0.0}), tests::kExact);
  CHECK_NEAR(h.update_discrete(), tests::vec({1.0, 2.0, 3.0}), tests::kExact);
}

TEST_CASE("Discrete blocks: period and offset are checked") {
  CHECK_THROWS_WITH_AS(tests::make_block("UnitDelay", {}),
                       doctest::Contains("missing required attribute 'period'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::UnitDelay("z", tests::vec({0.0}), 0.0, 0.0),
                       doctest::Contains("expected a finite period > 0 s, got 0"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::ZeroOrderHold("h", 0.1, 0.1),
                       doctest::Contains("expected 0 <= offset < period"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::DiscreteIntegrator("di", tests::vec({0.0}), 1.0, -0.5),
                       doctest::Contains("expected 0 <= offset < period"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::DiscreteIntegrator("di", Eigen::VectorXd(), 1.0, 0.0),
                       doctest::Contains("expected a scalar or a vector"), engine::ParameterError);
}

TEST_CASE("ZeroOrderHold: y = u at a hit, feedthrough, no state") {
  auto block = tests::make_block("ZeroOrderHold", {{"period", "0.2"}, {"offset", "0.1"}});
  CHECK(block->sample_time().is_discrete());
  CHECK(block->sample_time().period == 0.2);
  tests::BlockHarness h(*block);
  CHECK(h.feeds_through("in", "out"));
  h.set_sample_hit(true).set("in", {4.0, -1.0});
  CHECK_NEAR(h.eval("out"), tests::vec({4.0, -1.0}), tests::kExact);
  CHECK(h.discrete_states().size() == 0);
}

TEST_CASE("DiscreteIntegrator: forward Euler y[k] = x[k], x[k+1] = x[k] + T u[k]") {
  blocks::DiscreteIntegrator block("di", tests::vec({1.0}), 0.1, 0.0);
  tests::BlockHarness h(block);
  CHECK_FALSE(h.feeds_through("in", "out"));
  h.set_sample_hit(true).set("in", 2.0);
  CHECK(h.eval_scalar("out") == 1.0);
  CHECK_NEAR(h.update_discrete(), tests::vec({1.2}), tests::kRoundoff);
  CHECK_NEAR(h.eval_scalar("out"), 1.2, tests::kRoundoff);
  h.set("in", -4.0);
  CHECK_NEAR(h.update_discrete(), tests::vec({0.8}), tests::kRoundoff);
}

TEST_CASE("DiscreteIntegrator: default x0 = 0 broadcast, vector input") {
  auto block = tests::make_block("DiscreteIntegrator", {{"period", "0.5"}});
  tests::BlockHarness h(*block);
  h.set("in", {2.0, -2.0});
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, 0.0}), tests::kExact);
  CHECK_NEAR(h.update_discrete(), tests::vec({1.0, -1.0}), tests::kRoundoff);
}
