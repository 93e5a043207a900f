// Tests of the nonlinear blocks (blocks/nonlinear/): Saturation, HitCrossing, Switch.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/nonlinear/hit_crossing.h"
#include "blocks/nonlinear/saturation.h"
#include "blocks/nonlinear/switch.h"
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

// ---- Saturation ----------------------------------------------------------------------------

TEST_CASE("Saturation: y = clamp(u) with the region switched at major steps only") {
  blocks::Saturation block("sat", -1.0, 2.0);
  tests::BlockHarness h(block);
  CHECK(h.feeds_through("in", "out"));
  h.set("in", 0.5);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.5);
  CHECK_NEAR(h.zero_crossings(), tests::vec({1.5, -1.5}), tests::kRoundoff);  // u - lower, u - upper
  h.set("in", 3.0);
  CHECK(h.eval_scalar("out") == 3.0);  // inside a step: still the linear branch
  h.settle();
  CHECK(h.eval_scalar("out") == 2.0);
  h.set("in", -5.0);
  h.settle();
  CHECK(h.eval_scalar("out") == -1.0);
  CHECK(h.memory()[0] == -1.0);
}

TEST_CASE("Saturation: a located crossing decides the region even a rounding error short") {
  blocks::Saturation block("sat", -1.0, 2.0);
  tests::BlockHarness h(block);
  h.set("in", 2.0 - 1e-15);
  h.settle({0, +1});
  CHECK(h.eval_scalar("out") == 2.0);
  h.set("in", 2.0 + 1e-15);
  h.settle({0, -1});  // back inside through the upper edge
  CHECK(h.eval_scalar("out") == 2.0 + 1e-15);
}

TEST_CASE("Saturation: vector limits apply per element") {
  auto block = tests::make_block("Saturation", {{"lower", "[0 -1]"}, {"upper", "[1 1]"}});
  tests::BlockHarness h(*block);
  h.set("in", {-2.0, -2.0});
  h.settle();
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, -1.0}), tests::kExact);
  tests::BlockHarness wrong(*block);
  wrong.set("in", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(wrong.eval("out"), doctest::Contains("lower/upper have 2 elements"),
                       std::runtime_error);
}

TEST_CASE("Saturation: lower > upper and missing limits are rejected") {
  CHECK_THROWS_WITH_AS(blocks::Saturation("sat", 1.0, -1.0),
                       doctest::Contains("expected lower <= upper, got lower = 1 > upper = -1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Saturation", {{"lower", "0"}}),
                       doctest::Contains("missing required attribute 'upper'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Saturation", {{"lower", "[0 0]"}, {"upper", "[1 1 1]"}}),
                       doctest::Contains("expected as many elements as lower (2), got 3"),
                       engine::ParameterError);
}

// ---- HitCrossing ---------------------------------------------------------------------------

TEST_CASE("HitCrossing: 1 exactly at the major step of a rising crossing, 0 around it") {
  blocks::HitCrossing block("hc", 1.0, blocks::EdgeDirection::kRising);
  tests::BlockHarness h(block);
  CHECK_FALSE(h.feeds_through("in", "out"));
  h.set_time(0.0).set("in", 0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.0);
  CHECK_NEAR(h.zero_crossings(), tests::vec({-1.0}), tests::kExact);
  h.set_time(0.4).set("in", 1.0 - 1e-15);  // the located root
  h.settle({+1});
  CHECK(h.eval_scalar("out") == 1.0);
  h.set_time(0.41).set("in", 1.01);  // the next solver step
  CHECK(h.eval_scalar("out") == 0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.0);
  h.set_time(0.5).set("in", 0.5);  // falling: not counted for "rising"
  h.settle({-1});
  CHECK(h.eval_scalar("out") == 0.0);
}

TEST_CASE("HitCrossing: default level 0, direction either - a jump across counts too") {
  auto block = tests::make_block("HitCrossing", {});
  tests::BlockHarness h(*block);
  h.set_time(0.0).set("in", 2.0);
  h.settle();
  h.set_time(1.0).set("in", -3.0);  // e.g. a discrete input: no located root
  h.settle();
  CHECK(h.eval_scalar("out") == 1.0);
  CHECK_THROWS_WITH_AS(tests::make_block("HitCrossing", {{"direction", "up"}}),
                       doctest::Contains("expected 'rising', 'falling' or 'either', got 'up'"),
                       engine::ParameterError);
}

// ---- Switch --------------------------------------------------------------------------------

TEST_CASE("Switch: in1 while in2 >= threshold, else in3, from memory") {
  blocks::Switch block("sw", 0.5);
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in1", "in2", "in3"});
  CHECK(h.feeds_through("in1", "out"));
  CHECK(h.feeds_through("in3", "out"));
  CHECK_FALSE(h.feeds_through("in2", "out"));  // in2 acts through memory only
  h.set("in1", 10.0).set("in2", 0.5).set("in3", -10.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 10.0);  // u2 >= threshold, equality included
  CHECK_NEAR(h.zero_crossings(), tests::vec({0.0}), tests::kExact);
  h.set("in2", 0.0);
  CHECK(h.eval_scalar("out") == 10.0);  // inside a step: no switch
  h.settle();
  CHECK(h.eval_scalar("out") == -10.0);
}

TEST_CASE("Switch: a located crossing decides - vector data with scalar expansion") {
  auto block = tests::make_block("Switch", {});  // threshold 0
  tests::BlockHarness h(*block);
  h.set("in1", {1.0, 2.0}).set("in2", -1e-16).set("in3", 0.0);
  h.settle({+1});
  CHECK(h.output_shape("out") == Shape::vector(2));
  CHECK_NEAR(h.eval("out"), tests::vec({1.0, 2.0}), tests::kExact);
  h.settle({-1});
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, 0.0}), tests::kExact);
}

TEST_CASE("Switch: element-wise control and size checks") {
  blocks::Switch block("sw", 0.0);
  tests::BlockHarness h(block);
  h.set("in1", {1.0, 2.0}).set("in2", {1.0, -1.0}).set("in3", {3.0, 4.0});
  h.settle();
  CHECK_NEAR(h.eval("out"), tests::vec({1.0, 4.0}), tests::kExact);
  tests::BlockHarness bad(block);
  bad.set("in1", {1.0, 2.0}).set("in2", 0.0).set("in3", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(bad.eval("out"),
                       doctest::Contains("'in1' and 'in3' must have the same size"),
                       std::runtime_error);
  tests::BlockHarness ctl(block);
  ctl.set("in1", {1.0, 2.0}).set("in2", {0.0, 0.0, 0.0}).set("in3", 0.0);
  CHECK_THROWS_WITH_AS(ctl.eval("out"), doctest::Contains("control input 'in2' must be a scalar"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(tests::make_block("Switch", {{"threshold", "1/0"}}),
                       doctest::Contains("expected a finite number, got inf"),
                       engine::ParameterError);
}
