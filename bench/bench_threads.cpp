// N simulations of one shared CompiledDiagram, on 1 and on 2 threads.
//
// The model (blocks, layout, plan) is compiled once and shared read-only; each Simulation
// has its own Workspace. Diagram: diagrams/cobot/exp_5_3_line_free_resize.xml (chapter 5,
// t_end shortened to 1 s) unless another file is given. Each configuration runs the N
// simulations 3 times and keeps the fastest (the machine is shared). Checks that every run
// gives the serial result bit for bit. On a shared machine the wall times alone do not say
// whether the second thread got a core: each configuration also prints its CPU time (user +
// sys of the process) and utilisation (CPU / wall, at most the thread count), and the load
// average before and after.
//
//   usage: bench_threads [diagram.xml] [N]
// Prints the wall times and, last: 2-thread speed-up: X

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

#include "blocks/register_all.h"
#include "engine/compiling/compile.h"
#include "engine/model/registry.h"
#include "engine/running/simulation.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"

namespace {

double cpu_seconds() {  // user + sys of the whole process
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double load_average() {
  double l[1] = {0.0};
  return getloadavg(l, 1) == 1 ? l[0] : -1.0;
}

struct Timing {
  double wall = 1e300;
  double cpu = 0.0;  // of the fastest repetition
};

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
  lo.extra_tags = engine::kDiagramExtraTags;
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
  const double load_before = load_average();
  Timing t1, t2;
  for (int rep = 0; rep < 3; ++rep) {
    for (auto [threads, t] : {std::pair{1, &t1}, std::pair{2, &t2}}) {
      const double c0 = cpu_seconds();
      const double w = run_all(model, settings, n, threads, serial, differ);
      if (w < t->wall) *t = {w, cpu_seconds() - c0};
    }
  }
  std::printf("diagram: %s (%d blocks, %d states), t_end %g s, %d simulations of one model\n",
              file.c_str(), model->num_blocks(), model->tables.num_x, settings.t_end, n);
  std::printf("load average (1 min): %.2f before, %.2f after\n", load_before, load_average());
  for (auto [threads, t] : {std::pair{1, &t1}, std::pair{2, &t2}}) {
    std::printf("%d thread%s %.3f s wall (%.1f ms per simulation), %.3f s CPU, utilisation %.2f\n",
                threads, threads == 1 ? ": " : "s:", t->wall, 1e3 * t->wall / n, t->cpu,
                t->cpu / t->wall);
  }
  std::printf("runs differing from the serial result: %d of %d\n", differ.load(), 6 * n);
  std::printf("CPU per simulation, 2 threads / 1 thread: %.2f\n", t2.cpu / t1.cpu);
  std::printf("2-thread speed-up: %.2f\n", t1.wall / t2.wall);
  return differ.load() == 0 ? 0 : 1;
}
