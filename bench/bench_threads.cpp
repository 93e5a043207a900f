// N simulations of one shared CompiledDiagram, on 1 and on 2 threads (issue 8, item 1).
//
// The model (blocks, layout, plan) is compiled once and shared read-only; each Simulation
// has its own Workspace. Diagram: diagrams/cobot/exp_5_3_line_free_resize.xml (chapter 5,
// t_end shortened to 1 s) unless another file is given. Each configuration runs the N
// simulations 3 times and keeps the fastest (the machine is shared). Checks that every run
// gives the serial result bit for bit.
//
//   usage: bench_threads [diagram.xml] [N]
// Prints the wall times and, last: 2-thread speed-up: X

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "blocks/register_all.h"
#include "engine/compile.h"
#include "engine/registry.h"
#include "engine/simulation.h"
#include "engine/xml_loader.h"

namespace {

double run_all(const std::shared_ptr<const engine::CompiledDiagram>& model,
               const engine::RunSettings& settings, int n, int threads,
               const engine::RunResult& serial, std::atomic<int>& differ) {
  const auto t0 = std::chrono::steady_clock::now();
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) {
    pool.emplace_back([&] {
      while (next.fetch_add(1) < n) {
        engine::Simulation sim(model, settings);
        const engine::RunResult r = sim.run();
        if (!r.completed || r.log.data.size() != serial.log.data.size() ||
            std::memcmp(r.log.data.data(), serial.log.data.data(),
                        r.log.data.size() * sizeof(double)) != 0)
          ++differ;
      }
    });
  }
  for (auto& t : pool) t.join();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : BLOCKSIM_SOURCE_DIR
      "/diagrams/cobot/exp_5_3_line_free_resize.xml";
  const int n = argc > 2 ? std::atoi(argv[2]) : 8;
  engine::Registry reg;
  blocks::register_all(reg);
  engine::LoadOptions lo;
  lo.extra_tags = {"figure"};
  std::shared_ptr<engine::Diagram> d = engine::load_diagram(file, reg, lo);
  const auto model = engine::compile(d);
  engine::SimSettings shorter;
  if (argc <= 1) shorter.t_end = 1.0;
  const engine::RunSettings settings = engine::resolve_settings(d->settings, shorter, file);
  engine::Simulation first(model, settings);
  const engine::RunResult serial = first.run();
  if (!serial.completed) {
    std::fprintf(stderr, "run failed: %s\n", serial.error->what());
    return 1;
  }
  std::atomic<int> differ{0};
  double t1 = 1e300, t2 = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    t1 = std::min(t1, run_all(model, settings, n, 1, serial, differ));
    t2 = std::min(t2, run_all(model, settings, n, 2, serial, differ));
  }
  std::printf("diagram: %s (%d blocks, %d states), t_end %g s, %d simulations of one model\n",
              file.c_str(), model->num_blocks(), model->tables.num_x, settings.t_end, n);
  std::printf("1 thread:  %.3f s  (%.1f ms per simulation)\n", t1, 1e3 * t1 / n);
  std::printf("2 threads: %.3f s  (%.1f ms per simulation)\n", t2, 1e3 * t2 / n);
  std::printf("runs differing from the serial result: %d of %d\n", differ.load(), 6 * n);
  std::printf("2-thread speed-up: %.2f\n", t1 / t2);
  return differ.load() == 0 ? 0 : 1;
}
