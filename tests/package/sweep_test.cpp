// blocksim/sweep.h: the grid, run names, running points on threads over one compiled model,
// the manifest. The fixture tests/data/sweep/riccati.xml integrates x' = a x^2, x(0) = b, whose
// closed form x(t) = b / (1 - a b t) checks the metrics independently of the code under test.

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "blocksim/sweep.h"
#include "tests/support/tolerances.h"

namespace {

const std::string kRiccati = std::string(BLOCKSIM_SOURCE_DIR) + "/tests/data/sweep/riccati.xml";

using Values = std::vector<std::string>;
using Pairs = std::vector<std::pair<std::string, std::string>>;

blocksim::Sweep riccati_sweep() {
  blocksim::Sweep s;
  s.file = kRiccati;
  s.axes = {blocksim::parse_axis("a=-1,0.5,2"), blocksim::parse_axis("b=1:0.5:1.5")};
  s.metrics = {blocksim::parse_named_metric("x_end=final(x)"),
               blocksim::parse_named_metric("x_half=at(0.5, x)")};
  return s;
}

// x(t) = b / (1 - a b t), the closed form of the fixture.
double exact(double a, double b, double t) { return b / (1.0 - a * b * t); }

}  // namespace

TEST_CASE("sweep: --vary lists keep the text written, ranges are inclusive and rounded") {
  using blocksim::parse_axis;
  CHECK(parse_axis("loop.G3=2, 5,10").values == Values{"2", "5", "10"});
  CHECK(parse_axis("loop.G3=2, 5,10").path == "loop.G3");
  CHECK(parse_axis("v=[1, 2],[3 4]").values == Values{"[1, 2]", "[3 4]"});  // commas in []
  CHECK(parse_axis("k=2*pi").values == Values{"2*pi"});
  // 0.05 + 3 * 0.05 is 0.20000000000000001 in doubles: rounded to 15 digits it is 0.2
  CHECK(parse_axis("U=0.05:0.05:0.2").values == Values{"0.05", "0.1", "0.15", "0.2"});
  CHECK(parse_axis("U=0:0.1:0.3").values == Values{"0", "0.1", "0.2", "0.3"});  // 0.3/0.1 < 3
  CHECK(parse_axis("U=1:-0.5:0").values == Values{"1", "0.5", "0"});
  CHECK(parse_axis("U=1:1:1").values == Values{"1"});
  CHECK(parse_axis("U=0:0.4:1").values == Values{"0", "0.4", "0.8"});  // b need not be hit
}

TEST_CASE("sweep: bad --vary text is a SweepError that quotes it") {
  using blocksim::parse_axis;
  using blocksim::SweepError;
  CHECK_THROWS_WITH_AS(parse_axis("loop.G3"), doctest::Contains("--vary loop.G3: expected PATH="),
                       SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("=1,2"), doctest::Contains("no parameter path"), SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a="), doctest::Contains("no values"), SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a=1,,2"), doctest::Contains("value 2 of 3 is empty"),
                       SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a=0:0:1"), doctest::Contains("the step must not be 0"),
                       SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a=1:0.5:0"),
                       doctest::Contains("goes away from b = 0 (use a negative step"), SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a=0:x:1"),
                       doctest::Contains("the step of a:step:b is not a number: 'x'"), SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a=0:1"), doctest::Contains("3 numbers), got 2 parts"),
                       SweepError);
  CHECK_THROWS_WITH_AS(parse_axis("a=0:1e-9:1"), doctest::Contains("more than the 1000000"),
                       SweepError);
  CHECK_THROWS_WITH_AS(blocksim::parse_named_metric("1x=final(x)"),
                       doctest::Contains("the name '1x' is not a column name"), SweepError);
  CHECK_THROWS_WITH_AS(blocksim::parse_named_metric("e=max(x,,)"),
                       doctest::Contains("--metric e: metric \"max(x,,)\" at character 7"),
                       SweepError);
}

TEST_CASE("sweep: the cartesian order has the last axis fastest, zip pairs value by value") {
  const blocksim::Grid g({blocksim::parse_axis("a=1,2,3"), blocksim::parse_axis("b=x,y")}, false);
  REQUIRE(g.size() == 6);
  CHECK(g.point(0) == Pairs{{"a", "1"}, {"b", "x"}});
  CHECK(g.point(1) == Pairs{{"a", "1"}, {"b", "y"}});
  CHECK(g.point(2) == Pairs{{"a", "2"}, {"b", "x"}});
  CHECK(g.point(5) == Pairs{{"a", "3"}, {"b", "y"}});
  CHECK(g.paths() == Values{"a", "b"});

  const blocksim::Grid z({blocksim::parse_axis("a=1,2"), blocksim::parse_axis("b=x,y")}, true);
  REQUIRE(z.size() == 2);
  CHECK(z.point(1) == Pairs{{"a", "2"}, {"b", "y"}});

  CHECK_THROWS_WITH_AS(
      blocksim::Grid({blocksim::parse_axis("a=1,2,3"), blocksim::parse_axis("b=x,y")}, true),
      doctest::Contains("need the same length: a has 3, b has 2"), blocksim::SweepError);
  CHECK_THROWS_WITH_AS(
      blocksim::Grid({blocksim::parse_axis("a=1"), blocksim::parse_axis("a=2")}, false),
      doctest::Contains("--vary a is given twice"), blocksim::SweepError);
  CHECK_THROWS_AS(blocksim::Grid({}, false), blocksim::SweepError);
}

TEST_CASE("sweep: run names follow blocksim run's rule, made unique where values collide") {
  CHECK(blocksim::default_run_name("d/riccati.xml", {{"a", "0.5"}, {"b", "1"}}) ==
        "riccati__a=0.5__b=1");
  CHECK(blocksim::default_run_name("riccati.xml", {{"v", "[1 2]"}}) == "riccati__v=_1_2_");
  blocksim::Sweep s;
  s.file = "riccati.xml";
  s.axes = {blocksim::parse_axis("v=[1 2],[1_2],3")};
  const blocksim::Grid g(s.axes, false);
  CHECK(blocksim::point_run_name(s, g, 0) == "riccati__v=_1_2___0");
  CHECK(blocksim::point_run_name(s, g, 1) == "riccati__v=_1_2___1");
  CHECK(blocksim::point_run_name(s, g, 2) == "riccati__v=3");
}

TEST_CASE("sweep: no two points of a grid get the same run name, whatever their values hold") {
  // The separators: a value holding "__<later path>=" shifts the boundary between two values,
  // a last value ending in "__<digits>" looks like another point's "__<index>" suffix.
  {
    blocksim::Sweep s;
    s.file = "riccati.xml";
    s.axes = {blocksim::Axis{"a", {"1", "1__b=2"}, "a=1,1__b=2"},
              blocksim::Axis{"b", {"2__b=3", "3"}, "b=2__b=3,3"}};
    const blocksim::Grid g(s.axes, false);
    std::set<std::string> names;
    for (long i = 0; i < g.size(); ++i) names.insert(blocksim::point_run_name(s, g, i));
    CHECK(names.size() == 4);
    // values that hold no separator keep the plain name
    CHECK(blocksim::point_run_name(s, g, 3) == "riccati__a=1__b=2__b=3__3");
    CHECK(blocksim::point_run_name(s, g, 1) == "riccati__a=1__b=3");
  }
  // Many random grids over the characters that make names ambiguous ('_' and '=', characters
  // replaced by '_', digits, the path names), 2 or 3 axes, with and without zip, values long
  // enough at times to be cut and hashed: every grid's names are all different.
  const std::vector<std::string> pieces{"_", "=", "1", "2", " ", "*", "__b=", "__c=",
                                        "__0", "__1", "__2", "__3", std::string(40, 'y')};
  std::mt19937 rng(20240601);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % n); };
  long grids = 0, collisions = 0;
  for (int round = 0; round < 20000; ++round) {
    const std::size_t naxes = 2 + pick(2);
    const bool zip = pick(4) == 0;
    const std::size_t nvalues = 2 + pick(5);
    std::vector<blocksim::Axis> axes;
    for (std::size_t k = 0; k < naxes; ++k) {
      blocksim::Axis a;
      a.path = std::string(1, static_cast<char>('a' + k));
      std::set<std::string> distinct;
      while (distinct.size() < nvalues) {
        std::string v;
        const std::size_t len = 1 + pick(3);
        for (std::size_t j = 0; j < len; ++j) v += pieces[pick(pieces.size())];
        distinct.insert(v);
      }
      a.values.assign(distinct.begin(), distinct.end());
      a.spec = a.path + "=...";
      axes.push_back(std::move(a));
    }
    blocksim::Sweep s;
    s.file = "d/riccati.xml";
    s.axes = axes;
    const blocksim::Grid g(axes, zip);
    std::map<std::string, long> seen;
    for (long i = 0; i < g.size(); ++i) {
      const std::string n = blocksim::point_run_name(s, g, i);
      const auto [it, fresh] = seen.emplace(n, i);
      if (!fresh) {
        std::string what;
        for (const auto& [p, v] : g.point(it->second)) what += " " + p + "='" + v + "'";
        what += " and";
        for (const auto& [p, v] : g.point(i)) what += " " + p + "='" + v + "'";
        ++collisions;
        if (collisions <= 3) FAIL_CHECK("points " << it->second << " and " << i << " are both named " << n << ":"
                             << what);
        break;
      }
    }
    ++grids;
  }
  CHECK(grids == 20000);
  CHECK(collisions == 0);
}

TEST_CASE("sweep: run_point sets the values on a copy of the base and evaluates the metrics") {
  const blocksim::Sweep s = riccati_sweep();
  const blocksim::Grid g(s.axes, s.zip);
  const blocksim::Model base = blocksim::prepare_base(s);
  // rtol 1e-10 in the file bounds the local error; on this growing solution the global error
  // accumulates to ~3e-8 relative at t = 1. 1e-6 relative still tells a wrong metric apart
  // (x at 0.5 and at the next row, 0.625, differ by more than 5 %).
  const tests::Tol tol{1e-9, 1e-6};
  for (long i = 0; i < g.size(); ++i) {
    const auto p = g.point(i);
    const double a = std::stod(p[0].second), b = std::stod(p[1].second);
    const blocksim::PointResult r = blocksim::run_point(base, s, g, i);
    CAPTURE(r.name);
    CAPTURE(r.message);
    CHECK(r.index == i);
    CHECK(r.params == p);
    if (a * b >= 1.0) {  // escapes before t_end = 1
      CHECK(r.status == blocksim::PointStatus::kFailed);
      CHECK(r.message.find("simulation failed at t = ") != std::string::npos);
      CHECK(r.message.find("block 'x' (Integrator)") != std::string::npos);
      REQUIRE(r.run.has_value());
      CHECK_FALSE(r.run->completed);
      // final(x) of a partial log is x at its last row; at(0.5, x) lies beyond it: NaN
      const engine::Log& log = r.run->log;
      const double t_last = log.at(log.rows() - 1, 0);
      CHECK(t_last < 1.0 / (a * b));
      CHECK_NEAR(r.metrics[0], exact(a, b, t_last), tol);
      CHECK(std::isnan(r.metrics[1]));
      CHECK(r.message.find("x_half: metric \"at(0.5, x)\": at(0.5, ...): the time is outside") !=
            std::string::npos);
    } else {
      REQUIRE(r.status == blocksim::PointStatus::kCompleted);
      CHECK(r.message.empty());
      CHECK_NEAR(r.metrics[0], exact(a, b, 1.0), tol);
      CHECK_NEAR(r.metrics[1], exact(a, b, 0.5), tol);
    }
  }
  // The base model is untouched by the points: its own a and b are the file's.
  CHECK(base.overrides().empty());
}

TEST_CASE("sweep: a value set() rejects is an error row with the located message") {
  blocksim::Sweep s = riccati_sweep();
  s.axes = {blocksim::parse_axis("a=1/,-1")};
  const blocksim::Grid g(s.axes, false);
  const blocksim::Model base = blocksim::prepare_base(s);
  const blocksim::PointResult bad = blocksim::run_point(base, s, g, 0);
  CHECK(bad.status == blocksim::PointStatus::kError);
  CHECK(bad.message.find("riccati.xml:") != std::string::npos);
  CHECK_FALSE(bad.run.has_value());
  CHECK(std::isnan(bad.metrics[0]));
  CHECK(blocksim::run_point(base, s, g, 1).status == blocksim::PointStatus::kCompleted);
}

TEST_CASE("sweep: prepare_base rejects an unknown path and a metric over an unknown column") {
  blocksim::Sweep s = riccati_sweep();
  s.axes = {blocksim::parse_axis("aa=1,2")};
  CHECK_THROWS_WITH_AS(blocksim::prepare_base(s), doctest::Contains("--vary aa=1,2: "),
                       blocksim::SweepError);
  s = riccati_sweep();
  s.metrics = {blocksim::parse_named_metric("m=max(abs(x_sqr))")};
  CHECK_THROWS_WITH_AS(blocksim::prepare_base(s),
                       doctest::Contains("unknown column 'x_sqr' (did you mean 'x_sq'?)"),
                       blocksim::SweepError);
}

TEST_CASE("sweep: run_points on 2 threads gives the rows of 1 thread, each point once") {
  const blocksim::Sweep s = riccati_sweep();
  const blocksim::Grid g(s.axes, s.zip);
  const blocksim::Model base = blocksim::prepare_base(s);
  std::vector<long> all;
  for (long i = 0; i < g.size(); ++i) all.push_back(i);
  auto collect = [&](int jobs) {
    std::mutex mu;
    std::map<long, std::string> rows;
    blocksim::run_points(base, s, g, all, jobs, [&](blocksim::PointResult&& r) {
      r.wall_s = 0;  // the one field that differs between runs
      std::lock_guard<std::mutex> lock(mu);
      CHECK(rows.count(r.index) == 0);
      rows[r.index] = blocksim::manifest_row(s, r);
    });
    return rows;
  };
  const auto one = collect(1), two = collect(2);
  CHECK(one.size() == static_cast<std::size_t>(g.size()));
  CHECK(one == two);
}

TEST_CASE("sweep: the manifest has one column per path and metric, rows sorted by index") {
  const blocksim::Sweep s = riccati_sweep();
  blocksim::PointResult r1, r0;
  r1.index = 1;
  r1.name = "n1";
  r1.params = {{"a", "-1"}, {"b", "1.5"}};
  r1.status = blocksim::PointStatus::kFailed;
  r1.wall_s = 0.25;
  r1.metrics = {0.5, std::nan("")};
  r1.message = "f.xml: simulation failed, \"x\"\n  hint: smaller";
  r0.index = 0;
  r0.name = "n0";
  r0.params = {{"a", "-1"}, {"b", "1"}};
  r0.status = blocksim::PointStatus::kCompleted;
  r0.metrics = {0.1, 2};
  CHECK(blocksim::manifest_csv(s, {&r1, &r0}) ==
        "index,run,a,b,status,wall_s,x_end,x_half,message\n"
        "0,n0,-1,1,completed,0.000000,0.1,2,\n"
        "1,n1,-1,1.5,failed,0.250000,0.5,nan,\"f.xml: simulation failed, \"\"x\"\" | hint: "
        "smaller\"\n");
}
