// User paths and references written once and differentiated exactly (blocks/cobot/user_curve.h):
// WorkspaceReference path="user" with R only (T, kN derived), its check (gaps and kinks
// located, no alarm at the legitimate joint of the figure eight, a wrong hand-written kN
// reported, also through ArcLengthEstimator: the closed loop's user path), UserResize, the Fcn
// `derivative` attribute, and the chapter-5 and chapter-7 experiments rerun with path=user.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/references.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/loading/expression.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"

namespace {

using Strings = std::vector<std::string>;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Derived against hand-written derivatives: 1e-14 absolute on values of magnitude <= ~2. Both
// are the same mathematical quantity computed by different roundings of a few operations
// (recurrence vs closed form, each op 1.1e-16 relative): they differ by a few ulps, < 1e-15;
// 1e-14 leaves a margin of ten, while any wrong rule is off by O(1e-2).
constexpr double kExact = 1e-14;

void check_vec(const VectorXd& got, const Vector3d& want, const std::string& what) {
  for (int j = 0; j < 3; ++j)
    CHECK_MESSAGE(std::abs(got(j) - want(j)) <= kExact,
                  what << "[" << j << "]: derived " << got(j) << ", hand-written " << want(j));
}

bool has(const Strings& w, const std::string& part) {
  for (const auto& s : w)
    if (s.find(part) != std::string::npos)
      return true;
  return false;
}

std::string join(const Strings& w) {
  std::string s;
  for (const auto& x : w) s += x + "\n";
  return s;
}

// The figure eight of examples/python/figure_eight_free_resize.py: two circles of radius r
// joined at the origin with a common tangent (the curvature changes sign at s = 2 pi r).
struct FigureEight {
  double r = 0.6;
  std::string P() const {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", 2 * std::numbers::pi * r);
    return b;
  }
  std::string R() const {
    return "r*sin(s/r), (s<" + P() + "?1:-1)*r*(1-cos(s/r)), 0";
  }
  std::string T() const { return "cos(s/r), (s<" + P() + "?1:-1)*sin(s/r), 0"; }
  std::string kN() const { return "-sin(s/r)/r, (s<" + P() + "?1:-1)*cos(s/r)/r, 0"; }
  engine::ExpressionScope scope() const {
    engine::ExpressionScope sc;
    sc.set("r", r);
    return sc;
  }
};

}  // namespace

TEST_CASE("User path: R alone, T and kN derived equal the line, helix and figure-eight ones") {
  // helix: the closed forms of references.h (S-58)
  engine::ExpressionScope hs;
  hs.set("a", 0.464);
  hs.set("c", 1.0);
  hs.set("k", std::hypot(0.464, 1.0));
  auto helix = tests::make_block("WorkspaceReference",
                                 {{"path", "user"}, {"R", "a*cos(s/k), a*sin(s/k), c*s/k"}}, hs);
  tests::BlockHarness h(*helix);
  for (double s = -3.0; s <= 8.0; s += 0.37) {
    CAPTURE(s);
    const blocks::cobot::PathPoint q = blocks::cobot::helix_path(s, 0.464, 1.0);
    h.set("s", s);
    check_vec(h.eval("R"), q.R, "helix R");
    check_vec(h.eval("T"), q.T, "helix T");
    check_vec(h.eval("kN"), q.kN, "helix kN");
  }
  CHECK(helix->check_warnings().empty());

  // line (5.64)-(5.66), heading 0.3
  auto line = tests::make_block(
      "WorkspaceReference", {{"path", "user"}, {"R", "0.464 + s*cos(0.3), 0.1 + s*sin(0.3), 0.2"}});
  tests::BlockHarness l(*line);
  for (double s : {-1.0, 0.0, 0.5, 2.0}) {
    l.set("s", s);
    check_vec(l.eval("T"), Vector3d(std::cos(0.3), std::sin(0.3), 0), "line T");
    check_vec(l.eval("kN"), Vector3d::Zero(), "line kN");
  }

  // figure eight: the example's hand-written T and kN
  const FigureEight f;
  auto eight = tests::make_block("WorkspaceReference", {{"path", "user"}, {"R", f.R()}}, f.scope());
  tests::BlockHarness e(*eight);
  const double r = f.r, P = 2 * std::numbers::pi * r;
  for (double s = 0.0; s <= 2 * P; s += 0.05) {
    CAPTURE(s);
    const double sg = s < P ? 1.0 : -1.0;
    e.set("s", s);
    check_vec(e.eval("T"), Vector3d(std::cos(s / r), sg * std::sin(s / r), 0), "eight T");
    check_vec(e.eval("kN"), Vector3d(-std::sin(s / r) / r, sg * std::cos(s / r) / r, 0),
              "eight kN");
  }
}

TEST_CASE("User path check: the figure eight's joint is legitimate (no warning)") {
  // The curvature changes sign at s = 2 pi r where the two circles meet with a common tangent:
  // no gap, no kink. A check by finite differences across the joint warned there.
  const FigureEight f;
  char range[64];
  std::snprintf(range, sizeof range, "[0 %.17g]", 4 * std::numbers::pi * f.r);
  auto eight = tests::make_block(
      "WorkspaceReference",
      {{"path", "user"}, {"R", f.R()}, {"T", f.T()}, {"kN", f.kN()}, {"check_range", range}},
      f.scope());
  const Strings w = eight->check_warnings();
  CHECK_MESSAGE(w.empty(), join(w));
}

TEST_CASE("User path check: a kink and a gap are located") {
  auto kink = tests::make_block("WorkspaceReference",
                                {{"path", "user"},
                                 {"R", "s<1.5 ? s : 1.5, s<1.5 ? 0 : s-1.5, 0"},
                                 {"check_range", "[0 2]"}});
  const Strings k = kink->check_warnings();
  REQUIRE_MESSAGE(k.size() == 1, join(k));
  CHECK(k[0].find("user path: R has a kink at s = 1.5 m: T = dR/ds jumps from [1, 0, 0] to "
                  "[0, 1, 0]") != std::string::npos);

  auto gap = tests::make_block("WorkspaceReference", {{"path", "user"},
                                                      {"R", "0.464 + (s>0.7)*0.01, s, 0"},
                                                      {"check_range", "[0 1]"}});
  const Strings g = gap->check_warnings();
  REQUIRE_MESSAGE(g.size() == 1, join(g));
  CHECK(g[0].find("R has a gap at s = 0.7 m: R jumps from [0.464, 0.7, 0] to [0.474, 0.7, 0]") !=
        std::string::npos);

  // a kink through abs (no "?:"): located as well
  auto v = tests::make_block("WorkspaceReference", {{"path", "user"},
                                                    {"R", "s, abs(s - 0.25), 0"},
                                                    {"check_range", "[0 1]"}});
  CHECK(has(v->check_warnings(), "R has a kink at s = 0.25 m"));

  // kinks without any decision (no ?:, comparison, abs, min, max): found by the derivatives
  auto q = tests::make_block("WorkspaceReference", {{"path", "user"},
                                                    {"R", "s, sqrt((s - 0.25)^2), 0"},
                                                    {"check_range", "[0 1]"}});
  const Strings qw = q->check_warnings();
  CHECK_MESSAGE(has(qw, "R has a kink at s = 0.25 m: T = dR/ds jumps from [1, -1, 0] to [1, 1, 0]"),
                join(qw));
  auto hy = tests::make_block("WorkspaceReference", {{"path", "user"},
                                                     {"R", "s, hypot(s - 0.6, 0), 0"},
                                                     {"check_range", "[0 1]"}});
  CHECK(has(hy->check_warnings(), "R has a kink at s = 0.6 m"));
  // a smooth path of high curvature (radius 1/300 m, 50 turns over the range) is no kink
  auto fast = tests::make_block("WorkspaceReference", {{"path", "user"},
                                                       {"R", "cos(300*s)/300, sin(300*s)/300, 0"},
                                                       {"check_range", "[0 1]"}});
  const Strings fw = fast->check_warnings();
  CHECK_MESSAGE(fw.empty(), join(fw));
}

TEST_CASE("User path check: a wrong hand-written kN is reported, also in the estimator") {
  engine::ExpressionScope sc;
  sc.set("k", std::hypot(0.464, 1.0));
  const engine::Attributes::Raw attrs = {{"path", "user"},
                              {"R", "0.464*cos(s/k), 0.464*sin(s/k), s/k"},
                              {"T", "-0.464/k*sin(s/k), 0.464/k*cos(s/k), 1/k"},
                              {"kN", "-0.464/k^2*cos(s/k), 0.464/k^2*sin(s/k), 0"},
                              {"check_range", "[0 3]"}};
  auto ref = tests::make_block("WorkspaceReference", attrs, sc);
  const Strings w = ref->check_warnings();
  REQUIRE_MESSAGE(w.size() == 1, join(w));
  CHECK(w[0].find("user path: kN does not match d2R/ds2 (derived exactly from R)") !=
        std::string::npos);
  CHECK(w[0].find("component 2 (Y)") != std::string::npos);
  CHECK(w[0].find("the run uses d2R/ds2") != std::string::npos);

  // The closed loop's reference path is the estimator's own: checked the same way.
  auto est = tests::make_block("ArcLengthEstimator", attrs, sc);
  CHECK(est->check_warnings() == w);

  // and the run uses the derived kN: the estimator's kN_ref is d2R/ds2, not the given one
  tests::BlockHarness e(*est);
  e.set("R_c", {0.464, 0.0, 0.0});
  const VectorXd kN = e.eval("kN_ref");
  CHECK(kN(1) <= 0.0);  // -0.464/k^2 sin(s/k) at s ~ 0: pointing to the axis
}

TEST_CASE("User path: a given T that is right gives no warning, |T| != 1 still does") {
  auto ok = tests::make_block("WorkspaceReference",
                              {{"path", "user"}, {"R", "0.464, s, 0"}, {"T", "0, 1, 0"},
                               {"kN", "derived"}});
  CHECK(ok->check_warnings().empty());
  auto fast = tests::make_block("WorkspaceReference", {{"path", "user"}, {"R", "2*s, 0, 0"}});
  const Strings f = fast->check_warnings();
  REQUIRE(f.size() == 1);
  CHECK(f[0].find("|T| = 2 at s = 0 m differs from 1 by 1 > 1e-06") != std::string::npos);
}

TEST_CASE("UserResize: dE and ddE derived, a kink of l located") {
  auto b = tests::make_block("UserResize", {{"E", "0.2 + 0.05*sin(2*s), -pi/6 + 0.1*s^2"}});
  tests::BlockHarness h(*b);
  for (double s : {0.0, 0.3, 1.7}) {
    h.set("s", s);
    const VectorXd E = h.eval("E"), dE = h.eval("dE"), ddE = h.eval("ddE");
    CHECK(std::abs(E(0) - (0.2 + 0.05 * std::sin(2 * s))) <= kExact);
    CHECK(std::abs(dE(0) - 0.1 * std::cos(2 * s)) <= kExact);
    CHECK(std::abs(ddE(0) + 0.2 * std::sin(2 * s)) <= kExact);
    CHECK(std::abs(E(1) - (-std::numbers::pi / 6 + 0.1 * s * s)) <= kExact);
    CHECK(std::abs(dE(1) - 0.2 * s) <= kExact);
    CHECK(std::abs(ddE(1) - 0.2) <= kExact);
  }
  CHECK(b->check_warnings().empty());
  auto kink = tests::make_block("UserResize", {{"E", "0.2 + max(0, s - 0.5)*0.1, pi/2"}});
  const Strings k = kink->check_warnings();
  REQUIRE_MESSAGE(k.size() == 1, join(k));
  CHECK(k[0].find("user resize reference: E has a kink at s = 0.5 m: E' jumps from [0, 0] to "
                  "[0.1, 0]") != std::string::npos);
  CHECK_THROWS_WITH_AS(tests::make_block("UserResize", {{"E", "0.2"}}),
                       doctest::Contains("expected 2 comma-separated expressions in s"),
                       engine::ParameterError);
}

TEST_CASE("Fcn derivative: [f, f', f'', f'''] from one expression, one-sided at a ?: joint") {
  auto cube = tests::make_block("Fcn", {{"expr", "u^3 - 2*u"}, {"derivative", "3"}});
  tests::BlockHarness c(*cube);
  c.set("in", 1.5);
  const VectorXd y = c.eval("out");
  REQUIRE(y.size() == 4);
  CHECK(y(0) == 1.5 * 1.5 * 1.5 - 2 * 1.5);
  CHECK(std::abs(y(1) - (3 * 1.5 * 1.5 - 2)) <= 1e-14);
  CHECK(std::abs(y(2) - 6 * 1.5) <= 1e-14);
  CHECK(std::abs(y(3) - 6) <= 1e-14);

  // a branch switch: C^1 joint at u = 1 (f'' jumps from 2 to 0)
  auto pw = tests::make_block("Fcn", {{"expr", "u < 1 ? u^2 : 2*u - 1"}, {"derivative", "2"}});
  tests::BlockHarness p(*pw);
  p.set("in", 1.0);  // u < 1 is false: the right branch, one-sided from the right
  CHECK(p.eval("out") == tests::vec({1.0, 2.0, 0.0}));
  p.set("in", 0.5);
  CHECK(p.eval("out") == tests::vec({0.25, 1.0, 2.0}));

  // a vector expression: stacked by derivative, [f1 f2 f1' f2']; the value is the plain Fcn's
  auto vec = tests::make_block("Fcn", {{"expr", "sin(u), u*cos(u)"}, {"derivative", "1"}});
  auto plain = tests::make_block("Fcn", {{"expr", "sin(u), u*cos(u)"}});
  tests::BlockHarness v(*vec), q(*plain);
  v.set("in", 0.7);
  q.set("in", 0.7);
  const VectorXd yv = v.eval("out"), yq = q.eval("out");
  REQUIRE(yv.size() == 4);
  CHECK(yv(0) == yq(0));  // bit for bit
  CHECK(yv(1) == yq(1));
  CHECK(std::abs(yv(2) - std::cos(0.7)) <= 1e-15);
  CHECK(std::abs(yv(3) - (std::cos(0.7) - 0.7 * std::sin(0.7))) <= 1e-15);

  // with respect to t, other inputs constant
  auto wt = tests::make_block("Fcn", {{"expr", "u1*t^2 + u2"}, {"inputs", "2"}, {"derivative", "2"},
                                      {"wrt", "t"}});
  tests::BlockHarness w(*wt);
  w.set("in1", 3.0).set("in2", 5.0).set_time(2.0);
  CHECK(w.eval("out") == tests::vec({17.0, 12.0, 6.0}));
}

TEST_CASE("Fcn derivative: bad derivative order and variable are located errors") {
  CHECK_THROWS_WITH_AS(tests::make_block("Fcn", {{"expr", "u"}, {"derivative", "4"}}),
                       doctest::Contains("attribute 'derivative': expected 0..3, got 4"),
                       engine::ParameterError);
  CHECK_THROWS_WITH_AS(
      tests::make_block("Fcn", {{"expr", "u1"}, {"inputs", "2"}, {"derivative", "1"}, {"wrt", "x"}}),
      doctest::Contains("attribute 'wrt': expected u1..u2 or t"), engine::ParameterError);
}

namespace {

// Every logged column of two runs agrees to 1e-12 relative + absolute: the derived T and kN
// differ from the closed forms by a few ulps (different roundings of the same quantities,
// ~1e-16), which the kinematics and the closed loop carry to the logs amplified by at most
// ~1e3 over these runs (measured: 4e-15 on exp_7_3_helix); 1e-12 keeps a margin, while a wrong
// derivative changes the runs by O(1e-3) or more.
void same_runs(const tests::Run& a, const tests::Run& b) {
  const engine::Log& x = a.result.log;
  const engine::Log& y = b.result.log;
  REQUIRE(a.result.completed);
  REQUIRE(b.result.completed);
  REQUIRE(x.columns == y.columns);
  REQUIRE(x.rows() == y.rows());
  REQUIRE(x.rows() > 10);
  double worst = 0.0;
  std::string where;
  for (long long i = 0; i < x.rows(); ++i)
    for (int j = 0; j < x.cols(); ++j) {
      const double e = std::abs(x.at(i, j) - y.at(i, j)) / (1.0 + std::abs(x.at(i, j)));
      if (!(e <= worst))
        worst = e, where = x.columns[j];
    }
  CHECK_MESSAGE(worst <= 1e-12, "largest difference " << worst << " in " << where);
}

}  // namespace

TEST_CASE("Chapter 5 and 7 experiments with path=user (R only) equal path=line / helix") {
  const std::string helix_R = "a*cos(s/sqrt(a^2+c^2)), a*sin(s/sqrt(a^2+c^2)), c*s/sqrt(a^2+c^2)";
  SUBCASE("E-5.3 line") {
    same_runs(tests::run_file("diagrams/cobot/exp_5_3_line_free_resize.xml"),
              tests::run_file("diagrams/cobot/exp_5_3_line_free_resize.xml", {},
                              {{"ws.path", "user"},
                               {"ws.R_user", "x0 + s*cos(heading), y0 + s*sin(heading), l_u*theta0"}}));
  }
  SUBCASE("E-5.4.1 helix") {
    same_runs(tests::run_file("diagrams/cobot/exp_5_4_1_helix_fixed_c1.xml"),
              tests::run_file("diagrams/cobot/exp_5_4_1_helix_fixed_c1.xml", {},
                              {{"ws.path", "user"}, {"ws.R_user", helix_R}}));
  }
  SUBCASE("E-7.3 line") {
    same_runs(tests::run_file("diagrams/cobot/exp_7_3_line.xml"),
              tests::run_file("diagrams/cobot/exp_7_3_line.xml", {},
                              {{"loop.path", "user"},
                               {"loop.R_user", "x0 + s*cos(pi/2), s*sin(pi/2), 0"}}));
  }
  SUBCASE("E-7.3 helix") {
    same_runs(tests::run_file("diagrams/cobot/exp_7_3_helix.xml"),
              tests::run_file("diagrams/cobot/exp_7_3_helix.xml", {},
                              {{"loop.path", "user"}, {"loop.R_user", helix_R}}));
  }
}
