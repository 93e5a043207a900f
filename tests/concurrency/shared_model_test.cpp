// One CompiledDiagram shared by many simulations on many threads: every run
// must equal the serial run bit for bit. Each Simulation has its own Workspace (signals,
// states, memory, block scratch such as Fcn's parser, caches); the model is read only.
// Also built with -fsanitize=thread by scripts/tsan.sh (a separate build, build-tsan/).

#include <atomic>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <doctest/doctest.h>

#include "engine/running/simulation.h"
#include "tests/support/run_diagram.h"

namespace {

constexpr int kThreads = 4;
constexpr int kRunsPerThread = 10;

bool same_bits(const engine::RunResult& a, const engine::RunResult& b) {
  return a.completed == b.completed && a.log.columns == b.log.columns &&
         a.log.data.size() == b.log.data.size() &&
         std::memcmp(a.log.data.data(), b.log.data.data(), a.log.data.size() * sizeof(double)) ==
             0;
}

// Serial run, then kThreads x kRunsPerThread runs of the same compiled model in parallel;
// returns how many of those differ from the serial one (or threw).
int differing_runs(const tests::Run& serial) {
  const auto model = serial.compiled;
  const engine::RunSettings settings = serial.result.settings;
  std::atomic<int> differ{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < kThreads; ++k) {
    pool.emplace_back([&] {
      for (int r = 0; r < kRunsPerThread; ++r) {
        try {
          engine::Simulation sim(model, settings);
          if (!same_bits(sim.run(), serial.result)) ++differ;
        } catch (...) {
          ++differ;
        }
      }
    });
  }
  for (auto& t : pool) t.join();
  return differ.load();
}

void check_shared(const std::string& file, double t_end) {
  engine::SimSettings shorter;
  shorter.t_end = t_end;  // keeps the test quick; the sharing is the same at any length
  const tests::Run serial = tests::run_file(file, shorter);
  INFO(file);
  REQUIRE(serial.result.completed);
  REQUIRE(serial.result.log.rows() > 1);
  CHECK(differing_runs(serial) == 0);
}

}  // namespace

TEST_CASE("Shared model: demo van_der_pol (Fcn parser in the workspace), 4 threads x 10 runs") {
  check_shared("diagrams/demo/van_der_pol.xml", 2.0);
}

TEST_CASE("Shared model: exp_5_3_line_free_resize (chapter 5), 4 threads x 10 runs") {
  check_shared("diagrams/cobot/exp_5_3_line_free_resize.xml", 0.2);
}

TEST_CASE("Shared model: exp_7_3_line (chapter 7: estimator, wheel kinematics caches)") {
  check_shared("diagrams/cobot/exp_7_3_line.xml", 0.05);
}

TEST_CASE("Shared model: a user path (WorkspaceReference parsers in the workspace)") {
  const std::string xml = R"(<diagram name="user_path" t_end="0.5" solver="cvode-bdf"
      rtol="1e-8" atol="1e-10" output_step="0.01">
    <block id="s" type="Clock"/>
    <block id="ref" type="WorkspaceReference" path="user" R="cos(s), sin(s), s"
           T="-sin(s), cos(s), 1" kN="-cos(s), -sin(s), 0"/>
    <block id="x" type="Integrator" x0="[0 0 0]"/>
    <connect from="s.out" to="ref.s"/>
    <connect from="ref.R" to="x.in"/>
    <log signal="ref.T" name="T"/>
    <log signal="x.out" name="x"/>
  </diagram>)";
  const tests::Run serial = tests::run_text(xml);
  REQUIRE(serial.result.completed);
  CHECK(differing_runs(serial) == 0);
}
