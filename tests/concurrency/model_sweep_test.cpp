// A parameter sweep on threads (blocksim/blocksim.h "Threads"): one base
// blocksim::Model copied per point, set() and run() on the copies concurrently. Every copy
// shares the base's compiled model, Diagram, blocks and ParameterTable; set() must only build
// new ones. Each point must equal, bit for bit, the same point done serially.
// Also built with -fsanitize=thread by scripts/tsan.sh (a separate build, build-tsan/).

#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <doctest/doctest.h>

#include "blocksim/blocksim.h"

namespace {

bool same_bits(const engine::RunResult& a, const engine::RunResult& b) {
  return a.completed == b.completed && a.log.columns == b.log.columns &&
         a.log.data.size() == b.log.data.size() &&
         std::memcmp(a.log.data.data(), b.log.data.data(), a.log.data.size() * sizeof(double)) ==
             0;
}

struct Point {
  std::vector<std::pair<std::string, std::string>> sets;
};

engine::RunResult run_point(const blocksim::Model& base, const Point& p,
                            const engine::SimSettings& s) {
  blocksim::Model m = base;  // a copy per point
  for (const auto& [path, value] : p.sets) m.set(path, value);
  return m.run(s).raw();
}

void check_sweep(const std::string& file, const std::vector<Point>& points, double t_end,
                 int threads) {
  INFO(file);
  const blocksim::Model base = blocksim::Model::load(file);
  engine::SimSettings s;
  s.t_end = t_end;  // keeps the test quick; the sharing is the same at any length
  std::vector<engine::RunResult> serial;
  for (const Point& p : points) serial.push_back(run_point(base, p, s));
  for (const auto& r : serial) REQUIRE(r.completed);

  std::vector<engine::RunResult> parallel(points.size());
  std::vector<std::string> errors(points.size());
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t k = t; k < points.size(); k += threads) {
        try {
          parallel[k] = run_point(base, points[k], s);
        } catch (const std::exception& e) {
          errors[k] = e.what();
        }
      }
    });
  for (auto& th : pool) th.join();
  for (std::size_t k = 0; k < points.size(); ++k) {
    INFO("point " << k);
    CHECK(errors[k] == "");
    CHECK(same_bits(parallel[k], serial[k]));
  }
  // The points differ from one another (the sweep is not trivially equal).
  CHECK_FALSE(same_bits(serial.front(), serial.back()));
}

}  // namespace

TEST_CASE("Model sweep: copies of one base model set and run on 4 threads equal the serial "
          "runs bit for bit (the G3 sweep of exp_7_3_line)") {
  std::vector<Point> points;
  for (const char* g3 : {"2", "5", "10", "20", "40", "80", "3", "7"})
    points.push_back({{{"loop.G3", g3}}});
  check_sweep(std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/cobot/exp_7_3_line.xml", points,
              0.2, 4);
}

TEST_CASE("Model sweep: fast-path, reload and recompile points mixed on 3 threads equal the "
          "serial runs bit for bit") {
  // a and outer.inner.g.k: fast path; T: reload (run setting); w0: recompile (size change).
  const std::vector<Point> points = {
      {{{"a", "1"}}},
      {{{"a", "4"}, {"outer.inner.g.k", "-m"}}},
      {{{"T", "0.7"}}},
      {{{"w0", "[1 2 3]"}}},
      {{{"sg", "-+"}, {"a", "0.5"}}},
      {{{"outer.c", "[2 2]"}}},
  };
  check_sweep(std::string(BLOCKSIM_SOURCE_DIR) + "/tests/data/model/sweep_top.xml", points, 1.0,
              3);
}
