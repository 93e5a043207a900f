// Tests of the resize-kinematics blocks (blocks/cobot/): the reference generators of Fig 5.2,
// 5.3, 5.7 and 5.17, the chapter-4 wheel blocks of Fig 5.4 and 5.6, and the closed-form
// WheelKinematics. The math core behind them is tested in cobot_math_test.cpp,
// cobot_math_fd_test.cpp and cobot_references_test.cpp; here: ports, feedthrough, the
// default-parameter path through the Registry, rejected parameters, the SPEC A.8 vector
// through the blocks (both routes), the generators against finite differences of their own
// outputs, the user path and its check warnings, and the SPEC 2.9 guard.

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/references.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/cobot/steering_rate.h"
#include "blocks/cobot/wheel_geometry.h"
#include "blocks/cobot/wheel_kinematics.h"
#include "blocks/cobot/wheel_speed.h"
#include "blocks/cobot/wheel_tangent.h"
#include "blocks/cobot/workspace_reference.h"
#include "blocks/register_all.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/tolerances.h"

namespace {

using Strings = std::vector<std::string>;
using Eigen::VectorXd;
using engine::Shape;
constexpr double kPi = std::numbers::pi;
constexpr tests::Tol kPrinted10{1e-9, 0.0};  // SPEC A.8 prints 10 decimals (rounding 5e-11)
constexpr tests::Tol kPrinted6{5e-7, 0.0};   // half a unit in the 6th printed decimal
constexpr tests::Tol kPrinted5{5e-6, 0.0};   // half a unit in the 5th printed decimal

// Central difference of f at s with the suite's step h = 1e-5 max(1, |s|) (kFiniteDiff).
VectorXd central(const std::function<VectorXd(double)>& f, double s) {
  const double h = 1e-5 * std::max(1.0, std::abs(s));
  return (f(s + h) - f(s - h)) / (2.0 * h);
}

// A single-input generator (input "s") evaluated at s: one output.
std::function<VectorXd(double)> output_of(tests::BlockHarness& h, const std::string& out) {
  return [&h, out](double s) -> VectorXd {
    h.set("s", s);
    return h.eval(out);
  };
}

// FD of `value` equals `deriv`, and FD of `deriv` equals `deriv2`, at every s (kFiniteDiff).
void check_derivative_chain(tests::BlockHarness& h, const std::string& value,
                            const std::string& deriv, const std::string& deriv2,
                            const std::vector<double>& s_values) {
  for (const double s : s_values) {
    INFO("s = " << s);
    const VectorXd fd1 = central(output_of(h, value), s);
    const VectorXd fd2 = central(output_of(h, deriv), s);
    h.set("s", s);
    CHECK_NEAR(fd1, h.eval(deriv), tests::kFiniteDiff);
    CHECK_NEAR(fd2, h.eval(deriv2), tests::kFiniteDiff);
  }
}

}  // namespace

// ---- ArcLengthSource -----------------------------------------------------------------------

TEST_CASE("ArcLengthSource: s = s0 + U t, Fig 5.7 / S-60 - default U = 0.5 m/s") {
  auto block = tests::make_block("ArcLengthSource", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names().empty());
  CHECK(h.output_names() == Strings{"s", "U"});
  h.set_time(2.0);
  CHECK_NEAR(h.eval_scalar("s"), 1.0, tests::kRoundoff);  // 2 s at 0.5 m/s (SPEC 5.4)
  CHECK_NEAR(h.eval_scalar("U"), 0.5, tests::kRoundoff);
  auto back = tests::make_block("ArcLengthSource", {{"U", "-0.2"}, {"s0", "1"}});  // pulled back (SPEC 3.7)
  tests::BlockHarness b(*back);
  b.set_time(3.0);
  CHECK_NEAR(b.eval_scalar("s"), 0.4, tests::kRoundoff);
  CHECK_NEAR(b.eval_scalar("U"), -0.2, tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("ArcLengthSource", {{"speed", "1"}}),
                       doctest::Contains("unknown attribute 'speed'"), engine::ParameterError);
}

// ---- WorkspaceReference --------------------------------------------------------------------

TEST_CASE("WorkspaceReference line, (5.64)-(5.66) / S-57: defaults give R = [0.464, s, 0]") {
  auto block = tests::make_block("WorkspaceReference", {{"path", "line"}});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"s"});
  CHECK(h.output_names() == Strings{"R", "T", "kN"});
  for (const char* out : {"R", "T", "kN"}) CHECK(h.feeds_through("s", out));
  h.set("s", 0.3);
  CHECK_NEAR(h.eval("R"), tests::vec({0.464, 0.3, 0.0}), tests::kRoundoff);
  CHECK_NEAR(h.eval("T"), tests::vec({0.0, 1.0, 0.0}), tests::kRoundoff);
  CHECK_NEAR(h.eval("kN"), tests::vec({0.0, 0.0, 0.0}), tests::kExact);
  CHECK(block->check_warnings().empty());

  auto other = tests::make_block("WorkspaceReference", {{"path", "line"},
                                           {"x0", "1"},
                                           {"y0", "2"},
                                           {"heading", "pi/6"},
                                           {"theta0", "0.5"},
                                           {"l_u", "0.8"}});
  tests::BlockHarness o(*other);
  o.set("s", 2.0);
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  CHECK_NEAR(o.eval("R"), tests::vec({1 + 2 * c, 2 + 2 * s, 0.8 * 0.5}), tests::kRoundoff);  // l_u theta0
  CHECK_NEAR(o.eval("T"), tests::vec({c, s, 0.0}), tests::kRoundoff);
}

TEST_CASE("WorkspaceReference helix, (5.67)-(5.69) / S-58: defaults a = 0.464, c = 1") {
  auto block = tests::make_block("WorkspaceReference", {{"path", "helix"}});
  auto c2 = tests::make_block("WorkspaceReference", {{"path", "helix"}, {"c", "2"}});
  tests::BlockHarness h(*block), h2(*c2);
  for (const double s : {0.0, 1.0, 4.2, -2.0}) {
    const blocks::cobot::PathPoint p = blocks::cobot::helix_path(s, 0.464, 1.0);
    const blocks::cobot::PathPoint q = blocks::cobot::helix_path(s, 0.464, 2.0);
    h.set("s", s);
    h2.set("s", s);
    CHECK_NEAR(h.eval("R"), p.R, tests::kRoundoff);
    CHECK_NEAR(h.eval("T"), p.T, tests::kRoundoff);
    CHECK_NEAR(h.eval("kN"), p.kN, tests::kRoundoff);
    CHECK_NEAR(h2.eval("T"), q.T, tests::kRoundoff);
  }
  h.set("s", 0.0);  // ER-10: T(0) = [0, a/k, c/k], kappaN(0) = [-a/k^2, 0, 0]
  CHECK_NEAR(h.eval("T"), tests::vec({0.0, 0.42090, 0.90711}), kPrinted5);
  CHECK_NEAR(h.eval("kN"), tests::vec({-0.38180, 0.0, 0.0}), kPrinted5);
  CHECK(block->check_warnings().empty());
}

TEST_CASE("WorkspaceReference accepts every attribute of every path kind (subsystem forwarding)") {
  const engine::Attributes::Raw all = {{"x0", "0.464"},
                                       {"y0", "0"},
                                       {"heading", "pi/2"},
                                       {"theta0", "0"},
                                       {"a", "0.464"},
                                       {"c", "1"},
                                       {"R", ""},
                                       {"T", ""},
                                       {"kN", ""},
                                       {"l_u", "1"},
                                       {"check_range", "[0 1]"}};
  for (const char* path : {"line", "helix"}) {
    engine::Attributes::Raw raw = all;
    raw.emplace_back("path", path);
    CHECK_NOTHROW(tests::make_block("WorkspaceReference", raw));
  }
  engine::Attributes::Raw user = all;
  user.emplace_back("path", "user");
  user[6].second = "0.464, s, 0";  // R, T, kN of the line
  user[7].second = "0, 1, 0";
  user[8].second = "0, 0, 0";
  auto block = tests::make_block("WorkspaceReference", user);
  tests::BlockHarness h(*block);
  h.set("s", 0.7);
  CHECK_NEAR(h.eval("R"), tests::vec({0.464, 0.7, 0.0}), tests::kRoundoff);
}

TEST_CASE("WorkspaceReference: rejected parameters and their messages") {
  using Raw = engine::Attributes::Raw;
  const auto rejects = [](const Raw& raw, const std::string& text) {
    CAPTURE(text);
    CHECK_THROWS_WITH_AS(tests::make_block("WorkspaceReference", raw), doctest::Contains(text.c_str()),
                         engine::ParameterError);
  };
  rejects({}, "missing required attribute 'path'");
  rejects({{"path", "circle"}},
          "attribute 'path': expected 'line', 'helix' or 'user', got 'circle'");
  rejects({{"path", "helx"}}, "did you mean 'helix'?");
  rejects({{"path", "helix"}, {"a", "0"}, {"c", "0"}}, "a helix needs a > 0 or c != 0");
  rejects({{"path", "line"}, {"l_u", "0"}}, "attribute 'l_u': expected a unit constant > 0");
  rejects({{"path", "line"}, {"check_range", "[1 0]"}}, "expected [from to] with from < to");
  rejects({{"path", "line"}, {"check_range", "[0 1 2]"}}, "expected [from to] (2 values, m)");
  rejects({{"path", "line"}, {"radius", "1"}}, "unknown attribute 'radius'");
  rejects({{"path", "user"}, {"T", "0, 1, 0"}, {"kN", "0, 0, 0"}},
          "attribute 'R': required for path=\"user\"");
  rejects({{"path", "user"}, {"R", "0.464, s"}, {"T", "0, 1, 0"}, {"kN", "0, 0, 0"}},
          "attribute 'R': expected 3 comma-separated expressions in s");
  rejects({{"path", "user"}, {"R", "0.464, s, 0"}, {"T", "0, q, 0"}, {"kN", "0, 0, 0"}},
          "attribute 'T': in '0, q, 0'");
}

TEST_CASE("WorkspaceReference: R -> T -> kN match finite differences for line, helix, user") {
  engine::ExpressionScope scope;
  scope.set("a", 0.464);
  scope.set("c", 2.0);
  scope.set("k", std::hypot(0.464, 2.0));
  const std::vector<std::unique_ptr<engine::Block>> paths = [&] {
    std::vector<std::unique_ptr<engine::Block>> v;
    v.push_back(tests::make_block("WorkspaceReference", {{"path", "line"}, {"heading", "0.3"}}));
    v.push_back(tests::make_block("WorkspaceReference", {{"path", "helix"}}));
    v.push_back(tests::make_block("WorkspaceReference", {{"path", "helix"}, {"a", "0.3"}, {"c", "0.464"}}));
    // An ellipse in the plane with theta = s (not arc-length parameterised; FD holds anyway).
    v.push_back(tests::make_block("WorkspaceReference",
                     {{"path", "user"},
                      {"R", "a*cos(s), 0.2*sin(s), s"},
                      {"T", "-a*sin(s), 0.2*cos(s), 1"},
                      {"kN", "-a*cos(s), -0.2*sin(s), 0"}},
                     scope));
    return v;
  }();
  for (const auto& block : paths) {
    tests::BlockHarness h(*block);
    check_derivative_chain(h, "R", "T", "kN", {-1.0, 0.0, 0.4, 1.3, 3.0, 7.5});
  }
}

TEST_CASE("WorkspaceReference user path = the helix expressions equals path=\"helix\"") {
  engine::ExpressionScope scope;  // diagram parameters, bound as constants
  scope.set("a", 0.464);
  scope.set("c", 1.0);
  scope.set("k", std::hypot(0.464, 1.0));
  auto user = tests::make_block("WorkspaceReference",
                   {{"path", "user"},
                    {"R", "a*cos(s/k), a*sin(s/k), c*s/k"},
                    {"T", "-(a/k)*sin(s/k), (a/k)*cos(s/k), c/k"},
                    {"kN", "-(a/k^2)*cos(s/k), -(a/k^2)*sin(s/k), 0"},
                    {"check_range", "[0 7]"}},
                   scope);
  auto helix = tests::make_block("WorkspaceReference", {{"path", "helix"}});
  tests::BlockHarness u(*user), h(*helix);
  for (const double s : {0.0, 0.5, 1.0, 2.5, 6.9, -3.0}) {
    u.set("s", s);
    h.set("s", s);
    for (const char* out : {"R", "T", "kN"}) {
      CAPTURE(out);
      CHECK_NEAR(u.eval(out), h.eval(out), tests::kRoundoff);
    }
  }
  CHECK(user->check_warnings().empty());  // a correct user path: no warning

  // Vector parameters by element, p[k] (1-based), as in Fcn.
  engine::ExpressionScope vs;
  engine::Value centre(2, 1);
  centre << 0.464, 0.1;
  vs.set("centre", centre);
  auto line = tests::make_block(
      "WorkspaceReference",
      {{"path", "user"}, {"R", "centre[1], centre[2] + s, 0"}, {"T", "0, 1, 0"}, {"kN", "0, 0, 0"}},
      vs);
  tests::BlockHarness l(*line);
  l.set("s", 0.25);
  CHECK_NEAR(l.eval("R"), tests::vec({0.464, 0.35, 0.0}), tests::kRoundoff);
  CHECK(line->check_warnings().empty());
}

TEST_CASE("WorkspaceReference check warnings: wrong T, wrong kN, |T| != 1 (SPEC 1.1)") {
  engine::ExpressionScope scope;
  scope.set("a", 0.464);
  scope.set("c", 1.0);
  scope.set("k", std::hypot(0.464, 1.0));
  const std::string R = "a*cos(s/k), a*sin(s/k), c*s/k";
  const std::string T = "-(a/k)*sin(s/k), (a/k)*cos(s/k), c/k";
  const std::string kN = "-(a/k^2)*cos(s/k), -(a/k^2)*sin(s/k), 0";

  // T without its third component: disagrees with dR/ds there (the run uses dR/ds, whose
  // norm is 1: no |T| warning).
  auto wrong_T = tests::make_block(
      "WorkspaceReference",
      {{"path", "user"}, {"R", R}, {"T", "-(a/k)*sin(s/k), (a/k)*cos(s/k), 0"}, {"kN", kN}}, scope);
  const Strings w = wrong_T->check_warnings();
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("user path: T does not match dR/ds (derived exactly from R)") !=
        std::string::npos);
  CHECK(w[0].find("component 3 (l_u theta)") != std::string::npos);
  CHECK(w[0].find("relative difference 0.907108") != std::string::npos);  // c/k, SPEC 2.11

  // kN with the wrong sign (pointing away from the axis).
  auto wrong_kN =
      tests::make_block("WorkspaceReference",
           {{"path", "user"}, {"R", R}, {"T", T}, {"kN", "(a/k^2)*cos(s/k), (a/k^2)*sin(s/k), 0"}},
           scope);
  const Strings k = wrong_kN->check_warnings();
  REQUIRE(k.size() == 1);
  CHECK(k[0].find("kN does not match d2R/ds2") != std::string::npos);
  CHECK(k[0].find("worst at s = 0 m") != std::string::npos);  // |kN_1| largest at p = 0

  // Consistent, but not arc-length parameterised: only the |T| warning.
  auto fast = tests::make_block("WorkspaceReference",
                   {{"path", "user"}, {"R", "2*s, 0, 0"}, {"T", "2, 0, 0"}, {"kN", "0, 0, 0"}});
  const Strings f = fast->check_warnings();
  REQUIRE(f.size() == 1);
  CHECK(f[0].find("|T| = 2 at s = 0 m differs from 1 by 1 > 1e-06") != std::string::npos);
}

// ---- FreeResize, ConstantSize (Fig 5.3) ----------------------------------------------------

TEST_CASE("FreeResize: P-1 defaults (dl = 0: constant size l0), ports, feedthrough") {
  auto block = tests::make_block("FreeResize", {{"alpha", "-pi/6"}});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"s"});
  CHECK(h.output_names() == Strings{"E", "dE", "ddE"});
  for (const char* out : {"E", "dE", "ddE"}) CHECK(h.feeds_through("s", out));
  h.set("s", 0.5);
  CHECK_NEAR(h.eval("E"), tests::vec({0.2, -kPi / 6}), tests::kRoundoff);
  CHECK_NEAR(h.eval("dE"), tests::vec({0.0, 0.0}), tests::kExact);
  CHECK_NEAR(h.eval("ddE"), tests::vec({0.0, 0.0}), tests::kExact);
}

TEST_CASE("FreeResize: E-5.3 wheel 1 window (P-2) equals free_resize - peak l0 + dl at x = 1/2") {
  auto block =
      tests::make_block("FreeResize",
           {{"alpha", "-pi/6"}, {"l0", "0.2"}, {"s0", "0.1"}, {"w", "0.4"}, {"dl", "0.05"}});
  tests::BlockHarness h(*block);
  const blocks::cobot::FreeResizeWindow win{0.1, 0.4, 0.05};
  for (const double s : {0.0, 0.15, 0.3, 0.42, 0.6}) {
    const blocks::cobot::ResizePoint e = blocks::cobot::free_resize(s, 0.2, win, -kPi / 6);
    h.set("s", s);
    CHECK_NEAR(h.eval("E"), e.E, tests::kRoundoff);
    CHECK_NEAR(h.eval("dE"), e.dE, tests::kRoundoff);
    CHECK_NEAR(h.eval("ddE"), e.ddE, tests::kRoundoff);
  }
  h.set("s", 0.3);
  CHECK_NEAR(h.eval("E")[0], 0.25, tests::kRoundoff);  // b(1/2) = 1
}

TEST_CASE("FreeResize: E -> dE -> ddE match finite differences, bump and smoothstep") {
  // Inside and outside the window (before, at, after), > 1e-3 m from its ends.
  for (const char* profile : {"bump", "smoothstep"}) {
    for (const double w : {0.4, 1.5}) {
      CAPTURE(profile);
      CAPTURE(w);
      auto block = tests::make_block("FreeResize", {{"alpha", "0.3"},
                                       {"s0", "0.1"},
                                       {"w", std::to_string(w)},
                                       {"dl", "0.05"},
                                       {"profile", profile}});
      tests::BlockHarness h(*block);
      check_derivative_chain(h, "E", "dE", "ddE",
                             {0.05, 0.12, 0.1 + 0.25 * w, 0.1 + 0.5 * w, 0.1 + 0.8 * w, 2.0});
    }
  }
  auto step = tests::make_block("FreeResize", {{"alpha", "0"}, {"dl", "0.05"}, {"profile", "smoothstep"}});
  tests::BlockHarness h(*step);
  h.set("s", 3.0);  // after the window: held at l0 + dl
  CHECK_NEAR(h.eval("E"), tests::vec({0.25, 0.0}), tests::kRoundoff);
  CHECK_NEAR(h.eval("dE"), tests::vec({0.0, 0.0}), tests::kExact);
}

TEST_CASE("FreeResize: rejected parameters") {
  CHECK_THROWS_WITH_AS(tests::make_block("FreeResize", {}),
                       doctest::Contains("missing required attribute 'alpha'"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("FreeResize", {{"alpha", "0"}, {"w", "0"}}),
                       doctest::Contains("attribute 'w': expected a window length > 0 m, got 0"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("FreeResize", {{"alpha", "0"}, {"w", "-1"}}),
                       doctest::Contains("got -1"), engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("FreeResize", {{"alpha", "0"}, {"profile", "ramp"}}),
                       doctest::Contains("expected 'bump' or 'smoothstep', got 'ramp'"),
                       engine::ParameterError);
}

TEST_CASE("ConstantSize: E = [l, alpha], E' = E'' = 0 - s unused, no feedthrough") {
  auto block = tests::make_block("ConstantSize", {{"alpha", "pi/2"}});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"s"});
  CHECK(h.output_names() == Strings{"E", "dE", "ddE"});
  for (const char* out : {"E", "dE", "ddE"}) CHECK_FALSE(h.feeds_through("s", out));
  h.set("s", 1.7);
  CHECK_NEAR(h.eval("E"), tests::vec({0.2, kPi / 2}), tests::kRoundoff);
  check_derivative_chain(h, "E", "dE", "ddE", {0.0, 1.0, 5.0});
  auto l22 = tests::make_block("ConstantSize", {{"l", "0.22"}, {"alpha", "0"}});
  tests::BlockHarness g(*l22);
  CHECK_NEAR(g.eval("E"), tests::vec({0.22, 0.0}), tests::kRoundoff);
  CHECK_THROWS_WITH_AS(tests::make_block("ConstantSize", {{"l", "0.2"}}),
                       doctest::Contains("missing required attribute 'alpha'"),
                       engine::ParameterError);
}

// ---- DiscAngle, SwashPlate, ResizeAssemble (Fig 5.17) --------------------------------------

TEST_CASE("DiscAngle, (5.70) / S-59: Fig 5.17 values at s = 0 and FD consistency") {
  auto block = tests::make_block("DiscAngle", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"s"});
  CHECK(h.output_names() == Strings{"beta", "dbeta", "ddbeta"});
  for (const char* out : {"beta", "dbeta", "ddbeta"}) CHECK(h.feeds_through("s", out));
  h.set("s", 0.0);
  CHECK_NEAR(h.eval_scalar("beta"), 0.2, tests::kRoundoff);  // SPEC 6, Fig 5.17
  CHECK_NEAR(h.eval_scalar("dbeta"), 0.3, tests::kRoundoff);
  CHECK_NEAR(h.eval_scalar("ddbeta"), 0.0, tests::kRoundoff);
  check_derivative_chain(h, "beta", "dbeta", "ddbeta", {0.0, 0.5, 1.0, 2.2, 6.9});
  auto other = tests::make_block("DiscAngle", {{"c_amp", "0.3"}, {"c_freq", "1.5"}, {"c_off", "-1"}});
  tests::BlockHarness o(*other);
  check_derivative_chain(o, "beta", "dbeta", "ddbeta", {0.0, 0.7, 4.0});
}

namespace {

// DiscAngle -> SwashPlate -> ResizeAssemble at s, wired by hand (Fig 5.17).
struct ForcedChain {
  std::unique_ptr<engine::Block> disc = tests::make_block("DiscAngle", {});
  std::unique_ptr<engine::Block> plate = tests::make_block("SwashPlate", {});
  std::unique_ptr<engine::Block> assemble;
  tests::BlockHarness hd{*disc}, hp{*plate};
  std::unique_ptr<tests::BlockHarness> ha;

  explicit ForcedChain(const std::string& alpha)
      : assemble(tests::make_block("ResizeAssemble", {{"alpha", alpha}})),
        ha(std::make_unique<tests::BlockHarness>(*assemble)) {}

  void at(double s) {
    hd.set("s", s);
    hp.set("beta", hd.eval_scalar("beta"))
        .set("dbeta", hd.eval_scalar("dbeta"))
        .set("ddbeta", hd.eval_scalar("ddbeta"));
    ha->set("l", hp.eval_scalar("l"))
        .set("dl", hp.eval_scalar("dl"))
        .set("ddl", hp.eval_scalar("ddl"));
  }
  VectorXd plate_out(double s, const std::string& out) {
    at(s);
    return hp.eval(out);
  }
  VectorXd assemble_out(double s, const std::string& out) {
    at(s);
    return ha->eval(out);
  }
};

}  // namespace

TEST_CASE("SwashPlate, (3.5) / S-5..S-8: ports, feedthrough, Fig 5.17 values at s = 0") {
  auto block = tests::make_block("SwashPlate", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"beta", "dbeta", "ddbeta"});
  CHECK(h.output_names() == Strings{"l", "dl", "ddl"});
  CHECK(h.feeds_through("beta", "l"));
  CHECK_FALSE(h.feeds_through("dbeta", "l"));
  CHECK_FALSE(h.feeds_through("ddbeta", "l"));
  CHECK(h.feeds_through("dbeta", "dl"));
  CHECK_FALSE(h.feeds_through("ddbeta", "dl"));
  CHECK(h.feeds_through("ddbeta", "ddl"));
  ForcedChain chain("0");
  chain.at(0.0);
  CHECK_NEAR(chain.hp.eval_scalar("l"), 0.267903, kPrinted6);  // SPEC 6, Fig 5.17
  CHECK_NEAR(chain.hp.eval_scalar("dl"), -0.013728, kPrinted6);
  CHECK_NEAR(chain.hp.eval_scalar("ddl"), -0.020205, kPrinted6);
  h.set("beta", 0.0).set("dbeta", 0.0).set("ddbeta", 0.0);
  CHECK_NEAR(h.eval_scalar("l"), 0.2725, tests::kRoundoff);  // d_r + d_c, fully extended
  h.set("beta", kPi);
  CHECK_NEAR(h.eval_scalar("l"), 0.0225, tests::kRoundoff);  // d_r - d_c
}

TEST_CASE("SwashPlate: chain rule S-8 against FD in s, and in time (Fig 7.4)") {
  ForcedChain chain("0");
  for (const double s : {0.0, 0.4, 1.0, 2.0, 5.3}) {
    INFO("s = " << s);
    const VectorXd fd_l = central([&](double x) { return chain.plate_out(x, "l"); }, s);
    const VectorXd fd_dl = central([&](double x) { return chain.plate_out(x, "dl"); }, s);
    chain.at(s);
    CHECK_NEAR(fd_l, chain.hp.eval("dl"), tests::kFiniteDiff);
    CHECK_NEAR(fd_dl, chain.hp.eval("ddl"), tests::kFiniteDiff);
  }
  // Time derivatives: beta(t) = 0.4 + 2 sin(t) fed as beta, beta_dot, beta_ddot gives l(t),
  // l_dot, l_ddot (the same formulas, Fig 7.4).
  auto block = tests::make_block("SwashPlate", {});
  tests::BlockHarness h(*block);
  const auto at_t = [&](double t, const std::string& out) -> VectorXd {
    h.set("beta", 0.4 + 2 * std::sin(t))
        .set("dbeta", 2 * std::cos(t))
        .set("ddbeta", -2 * std::sin(t));
    return h.eval(out);
  };
  for (const double t : {0.0, 0.9, 2.5}) {
    const VectorXd fd_l = central([&](double x) { return at_t(x, "l"); }, t);
    const VectorXd fd_dl = central([&](double x) { return at_t(x, "dl"); }, t);
    CHECK_NEAR(fd_l, at_t(t, "dl"), tests::kFiniteDiff);
    CHECK_NEAR(fd_dl, at_t(t, "ddl"), tests::kFiniteDiff);
  }
}

TEST_CASE("SwashPlate: rejected mechanism parameters") {
  CHECK_THROWS_WITH_AS(tests::make_block("SwashPlate", {{"d_c", "0.2"}}),
                       doctest::Contains("attribute 'd_c': expected a crank radius 0 < d_c < d_r "
                                         "= 0.1475 m, got 0.2"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("SwashPlate", {{"d_c", "0.1475"}}), doctest::Contains("d_c < d_r"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("SwashPlate", {{"d_r", "0"}}),
                       doctest::Contains("attribute 'd_r': expected a rod length > 0 m, got 0"),
                       engine::ParameterError);
}

TEST_CASE("ResizeAssemble (Fig 5.17): E, dE, ddE equal forced_resize - FD consistency") {
  auto block = tests::make_block("ResizeAssemble", {{"alpha", "-pi/6"}});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"l", "dl", "ddl"});
  CHECK(h.output_names() == Strings{"E", "dE", "ddE"});
  CHECK(h.feeds_through("l", "E"));
  CHECK_FALSE(h.feeds_through("dl", "E"));
  CHECK(h.feeds_through("dl", "dE"));
  CHECK_FALSE(h.feeds_through("l", "ddE"));
  CHECK(h.feeds_through("ddl", "ddE"));
  CHECK_THROWS_WITH_AS(tests::make_block("ResizeAssemble", {}),
                       doctest::Contains("missing required attribute 'alpha'"),
                       engine::ParameterError);

  ForcedChain chain("7*pi/6");
  for (const double s : {0.0, 0.6, 1.0, 3.3}) {
    INFO("s = " << s);
    const blocks::cobot::ResizePoint e = blocks::cobot::forced_resize(s, {}, {}, 7 * kPi / 6);
    chain.at(s);
    CHECK_NEAR(chain.ha->eval("E"), e.E, tests::kRoundoff);
    CHECK_NEAR(chain.ha->eval("dE"), e.dE, tests::kRoundoff);
    CHECK_NEAR(chain.ha->eval("ddE"), e.ddE, tests::kRoundoff);
    const VectorXd fd_E = central([&](double x) { return chain.assemble_out(x, "E"); }, s);
    const VectorXd fd_dE = central([&](double x) { return chain.assemble_out(x, "dE"); }, s);
    chain.at(s);
    CHECK_NEAR(fd_E, chain.ha->eval("dE"), tests::kFiniteDiff);
    CHECK_NEAR(fd_dE, chain.ha->eval("ddE"), tests::kFiniteDiff);
  }
}

// ---- Wheel blocks: ports, feedthrough, parameters ------------------------------------------

TEST_CASE("WheelTangent: ports, feedthrough, matrix outputs column-major, defaults") {
  auto block = tests::make_block("WheelTangent", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"R", "T", "E", "dE"});
  CHECK(h.output_names() == Strings{"t_i", "J_R", "J_E", "sigma_i"});
  for (const char* in : {"R", "T", "E", "dE"}) {
    CHECK(h.feeds_through(in, "t_i"));
    CHECK(h.feeds_through(in, "sigma_i"));
  }
  CHECK(h.feeds_through("R", "J_R"));
  CHECK(h.feeds_through("E", "J_E"));
  CHECK_FALSE(h.feeds_through("T", "J_R"));
  CHECK_FALSE(h.feeds_through("dE", "J_E"));
  // Prototype at psi = theta + alpha = 0.3 + 0.4: J_R = [[1, 0, -l s], [0, 1, l c]] (5.3)-(5.8).
  const double l = 0.25, psi = 0.7;
  h.set("R", {0.1, 0.2, 0.3}).set("T", {0.6, 0.8, 0.0}).set("E", {l, 0.4}).set("dE", {0.0, 0.0});
  CHECK(h.output_shape("J_R") == Shape::matrix(2, 3));
  CHECK(h.output_shape("J_E") == Shape::matrix(2, 2));
  CHECK_NEAR(h.eval("J_R"), tests::vec({1, 0, 0, 1, -l * std::sin(psi), l * std::cos(psi)}),
             tests::kRoundoff);  // column-major
  CHECK_NEAR(h.eval("J_E"),
             tests::vec({std::cos(psi), std::sin(psi), -l * std::sin(psi), l * std::cos(psi)}),
             tests::kRoundoff);
  CHECK_NEAR(h.eval("t_i"), tests::vec({0.6, 0.8}), tests::kRoundoff);  // pure translation
  CHECK_NEAR(h.eval_scalar("sigma_i"), 1.0, tests::kRoundoff);
}

TEST_CASE("Wheel operator parameters: geometry, d, l_u rejected with messages") {
  for (const char* type : {"WheelTangent", "WheelCurvature", "RefWheelPosition"}) {
    CAPTURE(type);
    CHECK_THROWS_WITH_AS(tests::make_block(type, {{"geometry", "foo"}}),
                         doctest::Contains("attribute 'geometry': expected 'prototype' or "
                                           "'offset', got 'foo'"),
                         engine::ParameterError);
    CHECK_THROWS_WITH_AS(tests::make_block(type, {{"d", "0.03"}}),
                         doctest::Contains("the wheel offset d = 0.03 m applies only to "
                                           "geometry=\"offset\""),
                         engine::ParameterError);
    CHECK_THROWS_WITH_AS(tests::make_block(type, {{"l_u", "-1"}}),
                         doctest::Contains("attribute 'l_u': expected a unit constant > 0 m/rad, "
                                           "got -1"),
                         engine::ParameterError);
    CHECK_NOTHROW(tests::make_block(type, {{"geometry", "prototype"}, {"d", "0"}}));  // forwarded d = 0
    CHECK_NOTHROW(tests::make_block(type, {{"geometry", "offset"}, {"d", "0.03"}, {"l_u", "0.8"}}));
  }
  CHECK_THROWS_WITH_AS(tests::make_block("WheelKinematics", {{"l_u", "0"}}),
                       doctest::Contains("attribute 'l_u': expected a unit constant > 0"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(tests::make_block("WheelKinematics", {{"geometry", "offset"}}),
                       doctest::Contains("unknown attribute 'geometry'"), engine::ParameterError);
}

TEST_CASE("WheelCurvature, WheelSpeed, SteeringRate, RefWheelPosition: ports and feedthrough") {
  auto curv = tests::make_block("WheelCurvature", {});
  tests::BlockHarness c(*curv);
  CHECK(c.input_names() == Strings{"R", "T", "kN", "E", "dE", "ddE"});
  CHECK(c.output_names() == Strings{"kn_i"});
  for (const char* in : {"R", "T", "kN", "E", "dE", "ddE"}) CHECK(c.feeds_through(in, "kn_i"));

  auto speed = tests::make_block("WheelSpeed", {});
  tests::BlockHarness s(*speed);
  CHECK(s.input_names() == Strings{"U", "sigma_i"});
  CHECK(s.output_names() == Strings{"u_i"});
  CHECK(s.feeds_through("U", "u_i"));
  CHECK(s.feeds_through("sigma_i", "u_i"));
  s.set("U", -0.5).set("sigma_i", 2.0);
  CHECK_NEAR(s.eval_scalar("u_i"), -0.25, tests::kRoundoff);  // u_i = U / sigma_i, S-24
  s.set("sigma_i", 0.0);
  CHECK_THROWS_WITH_AS(s.eval("u_i"), doctest::Contains("sigma_i = ds/ds_i must be finite and > 0"),
                       std::domain_error);

  auto rate = tests::make_block("SteeringRate", {});
  tests::BlockHarness r(*rate);
  CHECK(r.input_names() == Strings{"u_i", "t_i", "kn_i"});
  CHECK(r.output_names() == Strings{"phi_dot_i"});
  for (const char* in : {"u_i", "t_i", "kn_i"}) CHECK(r.feeds_through(in, "phi_dot_i"));

  auto pos = tests::make_block("RefWheelPosition", {});
  tests::BlockHarness p(*pos);
  CHECK(p.input_names() == Strings{"R", "E"});
  CHECK(p.output_names() == Strings{"r_i"});
  CHECK(p.feeds_through("R", "r_i"));
  CHECK(p.feeds_through("E", "r_i"));
}

TEST_CASE("SteeringRate: phi_dot = u * kappa for a wheel on a circle, eq. (4.1)") {
  blocks::SteeringRate block("rate");
  tests::BlockHarness h(block);
  const double R = 0.5, u = 0.2;  // radius [m], wheel speed [m/s]
  h.set("u_i", u).set("t_i", {0.0, 1.0}).set("kn_i", {-1.0 / R, 0.0});
  CHECK_NEAR(h.eval("phi_dot_i"), tests::vec({u / R}), tests::kRoundoff);
}

TEST_CASE("WheelKinematics: ports and the per-output feedthrough sets") {
  auto block = tests::make_block("WheelKinematics", {});
  tests::BlockHarness h(*block);
  CHECK(h.input_names() == Strings{"R", "T", "kN", "E", "dE", "ddE", "U"});
  CHECK(h.output_names() == Strings{"t_i", "kn_i", "sigma_i", "u_i", "phi_dot_i", "r_i", "phi_i"});
  CHECK(h.feeds_through("R", "r_i"));
  CHECK(h.feeds_through("E", "r_i"));
  CHECK_FALSE(h.feeds_through("T", "r_i"));
  CHECK_FALSE(h.feeds_through("kN", "t_i"));
  CHECK_FALSE(h.feeds_through("U", "t_i"));
  CHECK_FALSE(h.feeds_through("ddE", "sigma_i"));
  CHECK(h.feeds_through("dE", "phi_i"));
  CHECK_FALSE(h.feeds_through("kN", "u_i"));
  CHECK(h.feeds_through("U", "u_i"));
  CHECK(h.feeds_through("ddE", "kn_i"));
  CHECK_FALSE(h.feeds_through("U", "kn_i"));
  for (const char* in : {"R", "T", "kN", "E", "dE", "ddE", "U"})
    CHECK(h.feeds_through(in, "phi_dot_i"));
}

// ---- SPEC A.8 through the blocks -----------------------------------------------------------

namespace {

// The A.8 inputs produced by the generator blocks: ArcLengthSource at t = 2 s (s = 1 m,
// U = 0.5 m/s), WorkspaceReference helix c = 1, forced resize of wheel 1 (Fig 5.17).
struct A8 {
  VectorXd R, T, kN, E, dE, ddE;
  double s = 0.0, U = 0.0;
};

A8 a8_from_blocks() {
  A8 a;
  auto arc = tests::make_block("ArcLengthSource", {});
  tests::BlockHarness ha(*arc);
  ha.set_time(2.0);
  a.s = ha.eval_scalar("s");
  a.U = ha.eval_scalar("U");
  auto ref = tests::make_block("WorkspaceReference", {{"path", "helix"}, {"a", "0.464"}, {"c", "1"}});
  tests::BlockHarness hr(*ref);
  hr.set("s", a.s);
  a.R = hr.eval("R");
  a.T = hr.eval("T");
  a.kN = hr.eval("kN");
  ForcedChain chain("-pi/6");
  chain.at(a.s);
  a.E = chain.ha->eval("E");
  a.dE = chain.ha->eval("dE");
  a.ddE = chain.ha->eval("ddE");
  return a;
}

}  // namespace

TEST_CASE("SPEC A.8 through the blocks: chapter-4 route (Fig 5.4) and WheelKinematics") {
  const A8 a = a8_from_blocks();
  CHECK_NEAR(a.s, 1.0, tests::kRoundoff);
  CHECK_NEAR(a.R, tests::vec({0.2858362849, 0.3655046077, 0.9071079345}), kPrinted10);
  CHECK_NEAR(a.T, tests::vec({-0.3315521297, 0.2592843620, 0.9071079345}), kPrinted10);
  CHECK_NEAR(a.kN, tests::vec({-0.2351989021, -0.3007535676, 0}), kPrinted10);
  CHECK_NEAR(a.E, tests::vec({0.2672346822, -0.5235987756}), kPrinted10);
  CHECK_NEAR(a.dE, tests::vec({0.0145291141, 0}), kPrinted10);
  CHECK_NEAR(a.ddE, tests::vec({-0.0135064815, 0}), kPrinted10);

  const VectorXd t_1 = tests::vec({-0.6409686257, 0.7675670791});
  const VectorXd kn_1 = tests::vec({-1.1083557396, -0.9255494073});
  const double sigma_1 = 1.5679925212, u_1 = 0.3188790720, phi_dot_1 = 0.4604567591;
  const double phi_1 = 2.2665558712;
  const VectorXd r_1 = tests::vec({0.5336583187, 0.4654976822});

  SUBCASE("chapter-4 route: WheelTangent, WheelCurvature, WheelSpeed, SteeringRate, RefWheelPos") {
    auto tan = tests::make_block("WheelTangent", {});
    tests::BlockHarness ht(*tan);
    ht.set("R", a.R).set("T", a.T).set("E", a.E).set("dE", a.dE);
    CHECK_NEAR(ht.eval("t_i"), t_1, kPrinted10);
    CHECK_NEAR(ht.eval("J_R"), tests::vec({1, 0, 0, 1, -0.0999930746, 0.2478220338}), kPrinted10);
    CHECK_NEAR(ht.eval("J_E"), tests::vec({0.9273573015, 0.3741770107, -0.0999930746, 0.2478220338}),
               kPrinted10);
    CHECK_NEAR(ht.eval_scalar("sigma_i"), sigma_1, kPrinted10);

    auto curv = tests::make_block("WheelCurvature", {});
    tests::BlockHarness hc(*curv);
    hc.set("R", a.R).set("T", a.T).set("kN", a.kN).set("E", a.E).set("dE", a.dE).set("ddE", a.ddE);
    CHECK_NEAR(hc.eval("kn_i"), kn_1, kPrinted10);

    auto speed = tests::make_block("WheelSpeed", {});
    tests::BlockHarness hs(*speed);
    hs.set("U", a.U).set("sigma_i", ht.eval_scalar("sigma_i"));
    CHECK_NEAR(hs.eval_scalar("u_i"), u_1, kPrinted10);

    auto rate = tests::make_block("SteeringRate", {});
    tests::BlockHarness hp(*rate);
    hp.set("u_i", hs.eval_scalar("u_i")).set("t_i", ht.eval("t_i")).set("kn_i", hc.eval("kn_i"));
    CHECK_NEAR(hp.eval_scalar("phi_dot_i"), phi_dot_1, kPrinted10);

    auto pos = tests::make_block("RefWheelPosition", {});
    tests::BlockHarness hr(*pos);
    hr.set("R", a.R).set("E", a.E);
    CHECK_NEAR(hr.eval("r_i"), r_1, kPrinted10);
    const VectorXd t = ht.eval("t_i");
    CHECK_NEAR(std::atan2(t[1], t[0]), phi_1, kPrinted10);  // Fig 5.4's Atan2, S-75
  }

  SUBCASE("closed form: WheelKinematics") {
    auto kin = tests::make_block("WheelKinematics", {});
    tests::BlockHarness hk(*kin);
    hk.set("R", a.R).set("T", a.T).set("kN", a.kN).set("E", a.E).set("dE", a.dE).set("ddE", a.ddE);
    hk.set("U", a.U);
    CHECK_NEAR(hk.eval("t_i"), t_1, kPrinted10);
    CHECK_NEAR(hk.eval("kn_i"), kn_1, kPrinted10);
    CHECK_NEAR(hk.eval_scalar("sigma_i"), sigma_1, kPrinted10);
    CHECK_NEAR(hk.eval_scalar("u_i"), u_1, kPrinted10);
    CHECK_NEAR(hk.eval_scalar("phi_dot_i"), phi_dot_1, kPrinted10);
    CHECK_NEAR(hk.eval("r_i"), r_1, kPrinted10);
    CHECK_NEAR(hk.eval_scalar("phi_i"), phi_1, kPrinted10);
  }
}

TEST_CASE("Both block routes agree on random states (SPEC A.1: relative 1e-10), l_u = 0.8") {
  std::mt19937 rng(2008);
  std::uniform_real_distribution<double> U1(-1.0, 1.0);
  auto tan = tests::make_block("WheelTangent", {{"l_u", "0.8"}});
  auto curv = tests::make_block("WheelCurvature", {{"l_u", "0.8"}});
  auto kin = tests::make_block("WheelKinematics", {{"l_u", "0.8"}});
  tests::BlockHarness ht(*tan), hc(*curv), hk(*kin);
  const tests::Tol kRoutes{1e-10, 1e-10};
  int used = 0;
  for (int n = 0; n < 300; ++n) {
    const VectorXd R = tests::vec({U1(rng), U1(rng), kPi * U1(rng)});
    const VectorXd T = tests::vec({U1(rng), U1(rng), U1(rng)});
    const VectorXd kN = tests::vec({U1(rng), U1(rng), U1(rng)});
    const VectorXd E = tests::vec({0.2 + 0.1 * U1(rng), kPi * U1(rng)});
    const VectorXd dE = tests::vec({U1(rng), U1(rng)});
    const VectorXd ddE = tests::vec({U1(rng), U1(rng)});
    ht.set("R", R).set("T", T).set("E", E).set("dE", dE);
    if (ht.eval_scalar("sigma_i") > 20.0)
      continue;  // |v_i| < 0.05: rounding amplified
    ++used;
    hc.set("R", R).set("T", T).set("kN", kN).set("E", E).set("dE", dE).set("ddE", ddE);
    hk.set("R", R).set("T", T).set("kN", kN).set("E", E).set("dE", dE).set("ddE", ddE);
    hk.set("U", 0.5);
    CHECK_NEAR(hk.eval("t_i"), ht.eval("t_i"), kRoutes);
    CHECK_NEAR(hk.eval("sigma_i"), ht.eval("sigma_i"), kRoutes);
    CHECK_NEAR(hk.eval("kn_i"), hc.eval("kn_i"), kRoutes);
  }
  CHECK(used > 250);
}

TEST_CASE("Offset geometry through the blocks equals closed_form_offset (d = 0.03 m)") {
  const blocks::cobot::PathPoint p = blocks::cobot::helix_path(2.0, 0.464, 1.0);
  const blocks::cobot::ResizePoint e = blocks::cobot::forced_resize(2.0, {}, {}, kPi / 2);
  const blocks::cobot::WheelKinematics k = blocks::cobot::closed_form_offset(p, e, 0.5, 0.03);
  const engine::Attributes::Raw offset = {{"geometry", "offset"}, {"d", "0.03"}};
  auto tan = tests::make_block("WheelTangent", offset);
  auto curv = tests::make_block("WheelCurvature", offset);
  auto pos = tests::make_block("RefWheelPosition", offset);
  tests::BlockHarness ht(*tan), hc(*curv), hp(*pos);
  ht.set("R", p.R).set("T", p.T).set("E", e.E).set("dE", e.dE);
  hc.set("R", p.R).set("T", p.T).set("kN", p.kN).set("E", e.E).set("dE", e.dE).set("ddE", e.ddE);
  hp.set("R", p.R).set("E", e.E);
  const tests::Tol kRoutes{1e-10, 1e-10};
  CHECK_NEAR(ht.eval("t_i"), k.t, kRoutes);
  CHECK_NEAR(ht.eval_scalar("sigma_i"), k.sigma, kRoutes);
  CHECK_NEAR(hc.eval("kn_i"), k.kn, kRoutes);
  CHECK_NEAR(hp.eval("r_i"), k.r, tests::kRoundoff);
}

// ---- SPEC 2.9 guard ------------------------------------------------------------------------

TEST_CASE("Guard: R = 0, T = (0, 0, 1), l = 0 puts the wheel at the centre of rotation") {
  // Turning in place with the wheel on the axis: v_i = T_xy + l' e_r + l omega e_t = 0.
  const VectorXd R = tests::vec({0, 0, 0}), T = tests::vec({0, 0, 1}), kN = tests::vec({0, 0, 0});
  const VectorXd E = tests::vec({0.0, 0.4}), dE = tests::vec({0, 0}), ddE = tests::vec({0, 0});
  const char* kCore = "wheel is at the instantaneous centre of rotation";

  auto tan = tests::make_block("WheelTangent", {});
  tests::BlockHarness ht(*tan);
  ht.set("R", R).set("T", T).set("E", E).set("dE", dE);
  CHECK_THROWS_WITH_AS(ht.eval("t_i"), doctest::Contains(kCore), std::domain_error);

  auto curv = tests::make_block("WheelCurvature", {});
  tests::BlockHarness hc(*curv);
  hc.set("R", R).set("T", T).set("kN", kN).set("E", E).set("dE", dE).set("ddE", ddE);
  CHECK_THROWS_WITH_AS(hc.eval("kn_i"), doctest::Contains(kCore), std::domain_error);

  auto kin = tests::make_block("WheelKinematics", {});
  tests::BlockHarness hk(*kin);
  hk.set("R", R).set("T", T).set("kN", kN).set("E", E).set("dE", dE).set("ddE", ddE).set("U", 0.5);
  CHECK_THROWS_WITH_AS(hk.eval("phi_dot_i"), doctest::Contains(kCore), std::domain_error);

  auto pos = tests::make_block("RefWheelPosition", {});  // the position itself stays defined
  tests::BlockHarness hp(*pos);
  hp.set("R", R).set("E", E);
  CHECK_NEAR(hp.eval("r_i"), tests::vec({0, 0}), tests::kRoundoff);
}

// ---- Registry ------------------------------------------------------------------------------

TEST_CASE("cobot category: exactly these 24 documented types, each citing equations") {
  engine::Registry registry;
  blocks::register_all(registry);
  // Resize kinematics (chapters 4, 5), feedback (chapter 6), hardware (chapter 7).
  const Strings types = {
      "ArcLengthSource",    "WorkspaceReference", "FreeResize",        "ConstantSize",
      "DiscAngle",          "SwashPlate",         "ResizeAssemble",    "WheelTangent",
      "WheelCurvature",     "WheelSpeed",         "SteeringRate",      "RefWheelPosition",
      "WheelKinematics",    "ArcLengthEstimator", "WorkspaceFeedback", "ResizeFeedback",
      "MeasuredMotion",     "MeasuredResize",     "CobotPlant",        "SteeringMotor",
      "Encoder",            "EncoderToAngle",     "ArmKinematics",     "UserResize"};
  Strings in_category;
  for (const std::string& type : registry.types())
    if (registry.find(type)->doc.category == "cobot") in_category.push_back(type);
  CHECK(in_category.size() == types.size());
  for (const std::string& type : types) {
    CAPTURE(type);
    const engine::Registry::Entry* e = registry.find(type);
    REQUIRE(e != nullptr);
    CHECK(e->doc.category == "cobot");
    CHECK_FALSE(e->doc.reference.empty());
  }
}
