// Tests of the source blocks (blocks/sources/): Constant, Clock, Ramp, Step, Sine.

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/register_all.h"
#include "blocks/sources/clock.h"
#include "blocks/sources/constant.h"
#include "blocks/sources/ramp.h"
#include "blocks/sources/sine.h"
#include "blocks/sources/step.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

namespace {

using Strings = std::vector<std::string>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

TEST_CASE("Constant: y = value for a vector, no inputs, constant sample time") {
  blocks::Constant block("c", Eigen::Vector3d(1.0, -2.0, 3.5));
  tests::BlockHarness h(block);
  CHECK(h.input_names().empty());
  CHECK(h.output_names() == Strings{"out"});
  CHECK(block.sample_time().kind == engine::SampleTime::Kind::kConstant);
  CHECK_NEAR(h.eval("out"), Eigen::Vector3d(1.0, -2.0, 3.5), tests::kExact);
}

TEST_CASE("Constant: a matrix value keeps its shape and is stored column-major") {
  auto block = tests::make_block("Constant", {{"value", "[1 2; 3 4]"}});
  tests::BlockHarness h(*block);
  CHECK(h.output_shape("out") == engine::Shape::matrix(2, 2));
  CHECK_NEAR(h.eval("out"), Eigen::Vector4d(1.0, 3.0, 2.0, 4.0), tests::kExact);
}

TEST_CASE("Constant: value is required and must be finite") {
  CHECK_THROWS_WITH_AS(tests::make_block("Constant", {}),
                       doctest::Contains("missing required attribute 'value'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Constant("c", Eigen::MatrixXd::Constant(1, 2, kNaN)),
                       doctest::Contains("expected finite entries"), engine::ParameterError);
}

TEST_CASE("Clock: y = t") {
  blocks::Clock block("clk");
  tests::BlockHarness h(block);
  CHECK(h.output_names() == Strings{"out"});
  h.set_time(2.75);
  CHECK(h.eval_scalar("out") == 2.75);
  auto made = tests::make_block("Clock", {});
  CHECK(made->type() == "Clock");
}

TEST_CASE("Step: before until the major step at t = time, after from then on") {
  blocks::Step block("st", 2.0, -1.0, 4.0);
  tests::BlockHarness h(block);
  CHECK(h.output_names() == Strings{"out"});
  h.set_time(0.0);
  h.settle();
  CHECK(h.eval_scalar("out") == -1.0);
  CHECK_NEAR(h.zero_crossings(), Eigen::VectorXd::Constant(1, -2.0), tests::kRoundoff);
  // Inside a solver step past t = time the output must not switch by itself (memory only).
  h.set_time(2.5);
  CHECK(h.eval_scalar("out") == -1.0);
  CHECK(h.major_step());
  CHECK(h.eval_scalar("out") == 4.0);
  CHECK_FALSE(h.major_step());  // settled
}

TEST_CASE("Step: a located crossing switches even a rounding error before t = time") {
  blocks::Step block("st", 1.0, 0.0, 1.0);
  tests::BlockHarness h(block);
  h.set_time(1.0 - 1e-15);
  h.settle({+1});
  CHECK(h.eval_scalar("out") == 1.0);
}

TEST_CASE("Step: default parameters time = 1, before = 0, after = 1") {
  auto block = tests::make_block("Step", {});
  tests::BlockHarness h(*block);
  h.set_time(0.5);
  h.settle();
  CHECK(h.eval_scalar("out") == 0.0);
  h.set_time(1.0);
  h.settle();
  CHECK(h.eval_scalar("out") == 1.0);
}

TEST_CASE("Step: non-finite parameters are rejected") {
  CHECK_THROWS_WITH_AS(blocks::Step("st", kNaN, 0.0, 1.0), doctest::Contains("expected a finite number"),
                       engine::ParameterError);
  try {
    tests::make_block("Step", {{"after", "1/0"}});
    FAIL("after = 1/0 accepted");
  } catch (const engine::ParameterError& e) {
    CHECK(e.parameter() == "after");
  }
}

TEST_CASE("Ramp: initial before start_time, initial + slope (t - start_time) after") {
  blocks::Ramp block("r", 2.0, 1.0, 5.0);
  tests::BlockHarness h(block);
  h.set_time(0.5);
  h.settle();
  CHECK(h.eval_scalar("out") == 5.0);
  CHECK_NEAR(h.zero_crossings(), Eigen::VectorXd::Constant(1, -0.5), tests::kRoundoff);
  h.set_time(1.5);
  CHECK(h.eval_scalar("out") == 5.0);  // the kink waits for the major step
  h.settle();
  CHECK_NEAR(h.eval_scalar("out"), 6.0, tests::kRoundoff);
  h.set_time(3.0);
  CHECK_NEAR(h.eval_scalar("out"), 9.0, tests::kRoundoff);
}

TEST_CASE("Ramp: defaults slope 1, start 0, initial 0 give y = t") {
  auto block = tests::make_block("Ramp", {});
  tests::BlockHarness h(*block);
  h.set_time(0.0);
  h.settle();
  h.set_time(2.5);
  CHECK_NEAR(h.eval_scalar("out"), 2.5, tests::kRoundoff);
  CHECK_THROWS_WITH_AS(blocks::Ramp("r", 1.0, std::numeric_limits<double>::infinity(), 0.0),
                       doctest::Contains("expected a finite number"), engine::ParameterError);
}

TEST_CASE("Sine: y = A sin(w t + phase) + bias at the crest and a zero") {
  blocks::Sine block("s", 2.0, 3.0, 0.5, 1.0);
  tests::BlockHarness h(block);
  CHECK(h.output_names() == Strings{"out"});
  h.set_time((std::numbers::pi / 2 - 0.5) / 3.0);  // argument pi/2: crest
  CHECK_NEAR(h.eval_scalar("out"), 3.0, tests::kRoundoff);
  h.set_time((std::numbers::pi - 0.5) / 3.0);  // argument pi: y = bias
  CHECK_NEAR(h.eval_scalar("out"), 1.0, tests::kRoundoff);
}

TEST_CASE("Sine: defaults amplitude 1, frequency 1 rad/s, phase 0, bias 0") {
  auto block = tests::make_block("Sine", {{"frequency", "2"}});
  tests::BlockHarness h(*block);
  h.set_time(std::numbers::pi / 4);
  CHECK_NEAR(h.eval_scalar("out"), 1.0, tests::kRoundoff);
  CHECK_THROWS_WITH_AS(blocks::Sine("s", kNaN, 1.0, 0.0, 0.0), doctest::Contains("expected a finite number"),
                       engine::ParameterError);
}

TEST_CASE("Source registry: unknown attributes are rejected") {
  CHECK_THROWS_WITH_AS(tests::make_block("Sine", {{"freq", "2"}}), doctest::Contains("unknown attribute 'freq'"),
                       engine::ParameterError);
}
