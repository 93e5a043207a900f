// Tests of the math blocks (blocks/math/): Gain, Sum, Product, Fcn, Mux, Demux, Selector,
// DotProduct, CrossProduct, Norm, Atan2, Unwrap, Abs, MinMax.

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/math/abs.h"
#include "blocks/math/atan2.h"
#include "blocks/math/fcn.h"
#include "blocks/math/gain.h"
#include "blocks/math/min_max.h"
#include "blocks/math/mux.h"
#include "blocks/math/product.h"
#include "blocks/math/selector.h"
#include "blocks/math/sum.h"
#include "blocks/math/unwrap.h"
#include "blocks/math/vector_ops.h"
#include "blocks/register_all.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

namespace {

using Strings = std::vector<std::string>;
using engine::Shape;
constexpr double kPi = std::numbers::pi;

}  // namespace

// ---- Gain ----------------------------------------------------------------------------------

TEST_CASE("Gain: scalar k scales any input shape, y = k u") {
  blocks::Gain block("g", 2.5);
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in"});
  CHECK(h.output_names() == Strings{"out"});
  CHECK(h.feeds_through("in", "out"));
  h.set("in", {1.0, -2.0, 4.0});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({2.5, -5.0, 10.0}), tests::kRoundoff);
}

TEST_CASE("Gain: matrix k gives y = K u with sizes from K (3x2 times a 2-vector)") {
  Eigen::MatrixXd K(3, 2);
  K << 1, 2, 3, 4, 5, 6;
  blocks::Gain block("g", K);
  tests::BlockHarness h(block);
  h.set("in", {1.0, -1.0});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({-1.0, -1.0, -1.0}), tests::kRoundoff);
  tests::BlockHarness wrong(block);
  wrong.set("in", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(wrong.eval("out"), doctest::Contains("expects size 2, got 3"),
                       std::runtime_error);
}

TEST_CASE("Gain: vector k [a b c] multiplies element-wise, or scales a scalar input") {
  auto block = tests::make_block("Gain", {{"k", "[1 2 3]"}});
  tests::BlockHarness h(*block);
  h.set("in", {4.0, 5.0, 6.0});
  CHECK_NEAR(h.eval("out"), tests::vec({4.0, 10.0, 18.0}), tests::kRoundoff);
  tests::BlockHarness s(*block);
  s.set("in", 2.0);
  CHECK_NEAR(s.eval("out"), tests::vec({2.0, 4.0, 6.0}), tests::kRoundoff);
  tests::BlockHarness wrong(*block);
  wrong.set("in", {1.0, 2.0});
  CHECK_THROWS_WITH_AS(wrong.eval("out"), doctest::Contains("element-wise gain k has 3 elements"),
                       std::runtime_error);
}

TEST_CASE("Gain: k is required - matrix literal through the registry") {
  CHECK_THROWS_WITH_AS(tests::make_block("Gain", {}), doctest::Contains("missing required attribute 'k'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Gain", {{"k", "[]"}}), doctest::Contains("expected a scalar"),
                       engine::ParameterError);
  auto block = tests::make_block("Gain", {{"k", "[1 2; 3 4]"}});
  tests::BlockHarness h(*block);
  h.set("in", {1.0, 1.0});
  CHECK_NEAR(h.eval("out"), tests::vec({3.0, 7.0}), tests::kRoundoff);
}

// ---- Sum -----------------------------------------------------------------------------------

TEST_CASE("Sum: signs +-+ over 3-vectors, y = u1 - u2 + u3") {
  blocks::Sum block("s", "+-+");
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in1", "in2", "in3"});
  CHECK(h.feeds_through("in2", "out"));
  h.set("in1", {1.0, 2.0, 3.0}).set("in2", {10.0, 20.0, 30.0}).set("in3", {0.5, 0.5, 0.5});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({-8.5, -17.5, -26.5}), tests::kRoundoff);
}

TEST_CASE("Sum: a scalar input is expanded over a vector one") {
  blocks::Sum block("s", "+-");
  tests::BlockHarness h(block);
  h.set("in1", {1.0, 2.0}).set("in2", 3.0);
  CHECK(h.output_shape("out") == Shape::vector(2));
  CHECK_NEAR(h.eval("out"), tests::vec({-2.0, -1.0}), tests::kRoundoff);
}

TEST_CASE("Sum: one sign sums the elements of its single input 'in'") {
  blocks::Sum block("s", "-");
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in"});
  h.set("in", {1.0, 2.0, 4.0});
  CHECK(h.output_shape("out") == Shape::scalar());
  CHECK_NEAR(h.eval_scalar("out"), -7.0, tests::kRoundoff);
}

TEST_CASE("Sum: '|' spacers are ignored and a number N means N plus signs") {
  CHECK(blocks::Sum("s", "|+-").inputs().size() == 2);
  blocks::Sum three("s", "3");
  tests::BlockHarness h(three);
  h.set("in1", 1.0).set("in2", 2.0).set("in3", 4.0);
  CHECK_NEAR(h.eval_scalar("out"), 7.0, tests::kRoundoff);
}

TEST_CASE("Sum: rejected signs and differing input sizes") {
  CHECK_THROWS_WITH_AS(blocks::Sum("s", "+*"), doctest::Contains("expected only '+-'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Sum("s", ""), doctest::Contains("expected at least one"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Sum("s", "+-", 3),
                       doctest::Contains("expected 3 signs (one per input), got 2"),
                       engine::ParameterError);
  blocks::Sum block("s", "++");
  tests::BlockHarness h(block);
  h.set("in1", {1.0, 2.0, 3.0}).set("in2", {1.0, 2.0});
  CHECK_THROWS_WITH_AS(h.eval("out"),
                       doctest::Contains("input 'in2' has size 2 but 'in1' has size 3"),
                       std::runtime_error);
}

TEST_CASE("Sum: registry defaults to '++' - inputs alone gives N plus signs") {
  auto two = tests::make_block("Sum", {});
  CHECK(two->inputs().size() == 2);
  auto three = tests::make_block("Sum", {{"inputs", "3"}});
  tests::BlockHarness h(*three);
  h.set("in1", 1.0).set("in2", 2.0).set("in3", 3.0);
  CHECK_NEAR(h.eval_scalar("out"), 6.0, tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("Sum", {{"signs", "+-"}, {"inputs", "3"}}),
                       doctest::Contains("expected 3 signs"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Sum", {{"inputs", "0"}}),
                       doctest::Contains("expected an integer >= 1"), engine::ParameterError);
}

// ---- Product -------------------------------------------------------------------------------

TEST_CASE("Product: ops */ multiplies and divides element-wise") {
  blocks::Product block("p", "**/");
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in1", "in2", "in3"});
  h.set("in1", {2.0, 3.0}).set("in2", 4.0).set("in3", {8.0, 0.5});
  CHECK_NEAR(h.eval("out"), tests::vec({1.0, 24.0}), tests::kRoundoff);
}

TEST_CASE("Product: one operator multiplies (or divides by) the elements of its input") {
  blocks::Product mul("p", "*");
  tests::BlockHarness h(mul);
  h.set("in", {2.0, 3.0, -4.0});
  CHECK(h.output_shape("out") == Shape::scalar());
  CHECK_NEAR(h.eval_scalar("out"), -24.0, tests::kRoundoff);
  blocks::Product div("p", "/");
  tests::BlockHarness d(div);
  d.set("in", {2.0, 4.0});
  CHECK_NEAR(d.eval_scalar("out"), 0.125, tests::kRoundoff);
}

TEST_CASE("Product: rejected operators - registry default '**'") {
  CHECK_THROWS_WITH_AS(blocks::Product("p", "*+"), doctest::Contains("expected only '*/'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Product("p", "**", 1), doctest::Contains("expected 1 operators"),
                       engine::ParameterError);
  auto block = tests::make_block("Product", {});
  tests::BlockHarness h(*block);
  h.set("in1", 3.0).set("in2", 5.0);
  CHECK_NEAR(h.eval_scalar("out"), 15.0, tests::kRoundoff);
}

// ---- Fcn -----------------------------------------------------------------------------------

TEST_CASE("Fcn: scalar expression of two inputs and time") {
  blocks::Fcn block("f", 2, "u1*u2 + sin(t) + floor(2.7)");
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in1", "in2"});
  CHECK(h.feeds_through("in1", "out"));
  h.set("in1", 3.0).set("in2", -2.0).set_time(kPi / 2);
  CHECK_NEAR(h.eval_scalar("out"), -6.0 + 1.0 + 2.0, tests::kRoundoff);
}

TEST_CASE("Fcn: comma-separated expressions give a vector - u1[k] reads element k") {
  blocks::Fcn block("f", 2, "u1[1]*u2, u1[2] - u2, u1[3]");
  tests::BlockHarness h(block);
  h.set("in1", {2.0, 5.0, 7.0}).set("in2", 3.0);
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({6.0, 2.0, 7.0}), tests::kRoundoff);
}

TEST_CASE("Fcn: with one input, u and u[k] alias u1 and the port is 'in'") {
  blocks::Fcn block("f", 1, "u[2] * 10 + u1[1]");
  tests::BlockHarness h(block);
  CHECK(h.input_names() == Strings{"in"});
  h.set("in", {1.0, 2.0});
  CHECK_NEAR(h.eval_scalar("out"), 21.0, tests::kRoundoff);
}

TEST_CASE("Fcn: diagram parameters are bound as constants, vector elements as p[k]") {
  engine::ExpressionScope scope;
  scope.set("k", 3.0);
  scope.set("p", engine::Value(tests::vec({10.0, 20.0})));
  scope.set("u_max", 100.0);  // a name starting with 'u' is still a parameter
  auto block = tests::make_block("Fcn", {{"expr", "k*u1 + p[2] + u_max"}}, scope);
  tests::BlockHarness h(*block);
  h.set("in", 2.0);
  CHECK_NEAR(h.eval_scalar("out"), 6.0 + 20.0 + 100.0, tests::kRoundoff);
}

TEST_CASE("Fcn: rejected expressions name the expression") {
  CHECK_THROWS_WITH_AS(blocks::Fcn("f", 1, "sin(u1"), doctest::Contains("in 'sin(u1'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Fcn("f", 2, "u1 + u3"), doctest::Contains("u3"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Fcn("f", 1, "q[2]"), doctest::Contains("\"q[2]\""),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::Fcn("f", 0, "1"), doctest::Contains("expected an integer >= 1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Fcn", {}), doctest::Contains("missing required attribute 'expr'"),
                       engine::ParameterError);
}

TEST_CASE("Fcn: a vector input used as a scalar or indexed past its end is a size error") {
  blocks::Fcn plain("f", 1, "u1 * 2");
  tests::BlockHarness h(plain);
  h.set("in", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(h.eval("out"), doctest::Contains("uses u1 as a scalar"), std::runtime_error);
  blocks::Fcn past("f", 1, "u1[3]");
  tests::BlockHarness p(past);
  p.set("in", {1.0, 2.0});
  CHECK_THROWS_WITH_AS(p.eval("out"), doctest::Contains("uses u1[3] but input 'in' has 2"),
                       std::runtime_error);
}

// ---- Mux / Demux ---------------------------------------------------------------------------

TEST_CASE("Mux: widths [1 2] concatenate into a 3-vector") {
  auto block = tests::make_block("Mux", {{"widths", "[1 2]"}});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"in1", "in2"});
  h.set("in1", 7.0).set("in2", {8.0, 9.0});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({7.0, 8.0, 9.0}), tests::kExact);
}

TEST_CASE("Mux: inherited widths from 'inputs' - default two inputs") {
  auto block = tests::make_block("Mux", {{"inputs", "3"}});
  tests::BlockHarness h(*block);
  h.set("in1", {1.0, 2.0}).set("in2", 3.0).set("in3", {4.0, 5.0, 6.0});
  CHECK(h.output_shape("out") == Shape::vector(6));
  CHECK_NEAR(h.eval("out"), tests::vec({1.0, 2.0, 3.0, 4.0, 5.0, 6.0}), tests::kExact);
  CHECK(tests::make_block("Mux", {})->inputs().size() == 2);
}

TEST_CASE("Mux: rejected widths") {
  CHECK_THROWS_WITH_AS(blocks::Mux("m", std::vector<int>{1, 0}),
                       doctest::Contains("expected widths >= 1"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Mux", {{"widths", "[1 2]"}, {"inputs", "3"}}),
                       doctest::Contains("expected 2 (the number of widths), got 3"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Mux", {{"widths", "[1.5 2]"}}), doctest::Contains("expected integers"),
                       engine::ParameterError);
}

TEST_CASE("Demux: widths [1 2] split a 3-vector") {
  blocks::Demux block("d", std::vector<int>{1, 2});
  tests::BlockHarness h(block);
  CHECK(h.output_names() == Strings{"out1", "out2"});
  CHECK(h.feeds_through("in", "out2"));
  h.set("in", {1.0, 2.0, 3.0});
  CHECK_NEAR(h.eval("out1"), tests::vec({1.0}), tests::kExact);
  CHECK_NEAR(h.eval("out2"), tests::vec({2.0, 3.0}), tests::kExact);
}

TEST_CASE("Demux: widths must sum to the input size") {
  blocks::Demux block("d", std::vector<int>{1, 2});
  tests::BlockHarness h(block);
  h.set("in", {1.0, 2.0, 3.0, 4.0});
  CHECK_THROWS_WITH_AS(h.eval("out1"),
                       doctest::Contains("widths [1 2] sum to 3 but input 'in' has 4 elements"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(blocks::Demux("d", std::vector<int>{2, -1}),
                       doctest::Contains("expected widths >= 1"), engine::ParameterError);
}

TEST_CASE("Demux: outputs N splits equally - the input must be a multiple of N") {
  auto block = tests::make_block("Demux", {});  // default: 2 outputs
  tests::BlockHarness h(*block);
  h.set("in", {1.0, 2.0, 3.0, 4.0});
  CHECK(h.output_shape("out2") == Shape::vector(2));
  CHECK_NEAR(h.eval("out2"), tests::vec({3.0, 4.0}), tests::kExact);
  tests::BlockHarness odd(*block);
  odd.set("in", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(odd.eval("out1"), doctest::Contains("do not split into 2 equal outputs"),
                       std::runtime_error);
  CHECK_THROWS_WITH_AS(tests::make_block("Demux", {{"outputs", "0"}}),
                       doctest::Contains("expected an integer >= 1"), engine::ParameterError);
}

TEST_CASE("Mux inputs and Demux outputs: -1 is a count like any other, refused") {
  // The count's default (2) is the documented one; -1 is no longer read as "absent".
  CHECK_THROWS_WITH_AS(tests::make_block("Mux", {{"inputs", "-1"}}),
                       doctest::Contains("expected an integer >= 1, got -1"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Demux", {{"outputs", "-1"}}),
                       doctest::Contains("expected an integer >= 1, got -1"),
                       engine::ParameterError);
}

// ---- Selector ------------------------------------------------------------------------------

TEST_CASE("Selector: 1-based indices, any order") {
  auto block = tests::make_block("Selector", {{"indices", "[3 1 3]"}});
  tests::BlockHarness h(*block);
  h.set("in", {10.0, 20.0, 30.0});
  CHECK(h.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(h.eval("out"), tests::vec({30.0, 10.0, 30.0}), tests::kExact);
}

TEST_CASE("Selector: index 0 and indices past the input are rejected") {
  CHECK_THROWS_WITH_AS(blocks::Selector("s", {0, 1}), doctest::Contains("expected 1-based indices"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("Selector", {}), doctest::Contains("missing required attribute"),
                       engine::ParameterError);
  blocks::Selector block("s", {4});
  tests::BlockHarness h(block);
  h.set("in", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(h.eval("out"), doctest::Contains("index 4 exceeds input 'in' of size 3"),
                       std::runtime_error);
}

// ---- DotProduct / CrossProduct / Norm ------------------------------------------------------

TEST_CASE("DotProduct: [1 2 3] . [4 5 6] = 32 - sizes must match") {
  auto block = tests::make_block("DotProduct", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"in1", "in2"});
  h.set("in1", {1.0, 2.0, 3.0}).set("in2", {4.0, 5.0, 6.0});
  CHECK_NEAR(h.eval_scalar("out"), 32.0, tests::kRoundoff);
  tests::BlockHarness wrong(*block);
  wrong.set("in1", {1.0, 2.0}).set("in2", {1.0, 2.0, 3.0});
  CHECK_THROWS_WITH_AS(wrong.eval("out"), doctest::Contains("must have the same size, got 2 and 3"),
                       std::runtime_error);
}

TEST_CASE("CrossProduct: planar a_x b_y - a_y b_x and spatial a x b") {
  blocks::CrossProduct block("x");
  tests::BlockHarness planar(block);
  planar.set("in1", {2.0, 1.0}).set("in2", {-1.0, 3.0});
  CHECK(planar.output_shape("out") == Shape::scalar());
  CHECK_NEAR(planar.eval_scalar("out"), 7.0, tests::kRoundoff);
  tests::BlockHarness spatial(block);
  spatial.set("in1", {1.0, 2.0, 3.0}).set("in2", {4.0, 5.0, 6.0});
  CHECK(spatial.output_shape("out") == Shape::vector(3));
  CHECK_NEAR(spatial.eval("out"), tests::vec({-3.0, 6.0, -3.0}), tests::kRoundoff);
  spatial.set("in1", {1.0, 0.0, 0.0}).set("in2", {0.0, 1.0, 0.0});  // e_x x e_y = e_z
  CHECK_NEAR(spatial.eval("out"), tests::vec({0.0, 0.0, 1.0}), tests::kRoundoff);
  tests::BlockHarness four(block);
  four.set("in1", {1.0, 2.0, 3.0, 4.0}).set("in2", {1.0, 2.0, 3.0, 4.0});
  CHECK_THROWS_WITH_AS(four.eval("out"), doctest::Contains("must be 2- or 3-vectors"),
                       std::runtime_error);
}

TEST_CASE("Norm: |[3 4]| = 5") {
  auto block = tests::make_block("Norm", {});
  tests::BlockHarness h(*block);
  h.set("in", {3.0, -4.0});
  CHECK(h.output_shape("out") == Shape::scalar());
  CHECK_NEAR(h.eval_scalar("out"), 5.0, tests::kRoundoff);
}

// ---- Atan2 / Unwrap ------------------------------------------------------------------------

TEST_CASE("Atan2: four quadrants, in1 = y and in2 = x - a scalar x is expanded") {
  auto block = tests::make_block("Atan2", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"in1", "in2"});
  h.set("in1", {1.0, -1.0, 1.0}).set("in2", -1.0);
  CHECK_NEAR(h.eval("out"), tests::vec({3 * kPi / 4, -3 * kPi / 4, 3 * kPi / 4}), tests::kRoundoff);
  h.set("in1", {0.0, 1.0, -2.0}).set("in2", {1.0, 0.0, 2.0});
  CHECK_NEAR(h.eval("out"), tests::vec({0.0, kPi / 2, -kPi / 4}), tests::kRoundoff);
}

TEST_CASE("Unwrap: a wrap of atan2 across -pi/pi is removed, in minor and major steps") {
  blocks::Unwrap block("w");
  tests::BlockHarness h(block);
  CHECK(h.feeds_through("in", "out"));
  h.set("in", 3.0);
  h.settle();  // t0: primes u_last, y = u
  CHECK_NEAR(h.eval_scalar("out"), 3.0, tests::kRoundoff);
  // The angle moves on by 0.3 rad and wraps: the input reads 3.3 - 2 pi.
  h.set("in", 3.3 - 2 * kPi);
  CHECK_NEAR(h.eval_scalar("out"), 3.3, tests::kRoundoff);  // minor step: already continuous
  CHECK_FALSE(h.major_step());  // k = 1 is bookkeeping: y unchanged, no solver restart
  CHECK_NEAR(h.eval_scalar("out"), 3.3, tests::kRoundoff);
  CHECK(h.memory()[0] == 1.0);  // k
  h.set("in", 3.5 - 2 * kPi);   // no further wrap
  h.settle();
  CHECK_NEAR(h.eval_scalar("out"), 3.5, tests::kRoundoff);
  h.set("in", 3.0);  // back across: the angle decreases by 0.5 and unwraps again
  CHECK_NEAR(h.eval_scalar("out"), 3.0, tests::kRoundoff);
  h.settle();
  CHECK(h.memory()[0] == 0.0);
}

TEST_CASE("Unwrap: changes below pi are not wraps") {
  blocks::Unwrap block("w");
  tests::BlockHarness h(block);
  h.set("in", {0.0, -1.0});
  h.settle();
  h.set("in", {3.0, -4.0});  // |change| = 3 < pi
  h.settle();
  CHECK_NEAR(h.eval("out"), tests::vec({3.0, -4.0}), tests::kRoundoff);
}

// ---- Abs / MinMax --------------------------------------------------------------------------

TEST_CASE("Abs: element-wise |u|") {
  auto block = tests::make_block("Abs", {});
  tests::BlockHarness h(*block);
  h.set("in", {-1.5, 0.0, 2.0});
  CHECK_NEAR(h.eval("out"), tests::vec({1.5, 0.0, 2.0}), tests::kExact);
  CHECK_THROWS_WITH_AS(tests::make_block("Abs", {{"k", "1"}}), doctest::Contains("takes no attributes"),
                       engine::ParameterError);
}

TEST_CASE("MinMax: element-wise over inputs, or over the elements of one input") {
  blocks::MinMax two("mm", "max", 2);
  tests::BlockHarness h(two);
  CHECK(h.input_names() == Strings{"in1", "in2"});
  h.set("in1", {1.0, 5.0}).set("in2", {3.0, 2.0});
  CHECK_NEAR(h.eval("out"), tests::vec({3.0, 5.0}), tests::kExact);
  auto one = tests::make_block("MinMax", {});  // default: min over the elements of one input
  tests::BlockHarness o(*one);
  CHECK(o.input_names() == Strings{"in"});
  o.set("in", {4.0, -2.0, 7.0});
  CHECK(o.output_shape("out") == Shape::scalar());
  CHECK(o.eval_scalar("out") == -2.0);
}

TEST_CASE("MinMax: rejected function and input count") {
  CHECK_THROWS_WITH_AS(blocks::MinMax("mm", "avg", 1), doctest::Contains("expected 'min' or 'max'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(blocks::MinMax("mm", "min", 0),
                       doctest::Contains("expected an integer >= 1"), engine::ParameterError);
}
