// Benchmark (not a test): applying a parameter change to exp_7_3_line.xml (71 blocks) by the
// two paths of engine/reinit.h. Each repetition loads the files again with --set loop.G3=V
// (the loader re-evaluates every attribute and builds every block), then either swaps the
// fresh blocks into a copy of the compiled model (no compile) or compiles anew.
//   build/bench/bench_params [repetitions]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "blocks/register_all.h"
#include "engine/compile.h"
#include "engine/reinit.h"
#include "engine/xml_loader.h"

#ifndef BLOCKSIM_SOURCE_DIR
#define BLOCKSIM_SOURCE_DIR "."
#endif

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::atoi(argv[1]) : 50;
  const std::string file = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/cobot/exp_7_3_line.xml";
  engine::Registry reg;
  blocks::register_all(reg);
  engine::LoadOptions lo;
  lo.extra_tags = {"figure"};
  auto load = [&](int k) {
    lo.overrides = {{"loop.G3", std::to_string(5 + k % 10)}};
    return std::shared_ptr<engine::Diagram>(engine::load_diagram(file, reg, lo));
  };
  const auto base = engine::compile(load(0));
  using clock = std::chrono::steady_clock;
  double t_load = 0, t_swap = 0, t_compile = 0;
  for (int k = 0; k < reps; ++k) {
    const auto t0 = clock::now();
    const auto fresh = load(k + 1);
    const auto t1 = clock::now();
    engine::ReinitReport rep;
    const auto swapped = engine::reinitialize(*base, fresh, &rep);
    const auto t2 = clock::now();
    const auto compiled = engine::compile(fresh);
    const auto t3 = clock::now();
    if (!swapped || !compiled) {
      std::fprintf(stderr, "reinitialize refused: %s\n", rep.why.c_str());
      return 1;
    }
    t_load += std::chrono::duration<double>(t1 - t0).count();
    t_swap += std::chrono::duration<double>(t2 - t1).count();
    t_compile += std::chrono::duration<double>(t3 - t2).count();
  }
  const double ms = 1e3 / reps;
  std::printf("exp_7_3_line.xml, %d blocks, %d repetitions, per change:\n", base->num_blocks(), reps);
  std::printf("  load + evaluate (both paths): %.3f ms\n", t_load * ms);
  std::printf("  re-initialise (swap, no compile): %.3f ms  -> total %.3f ms\n", t_swap * ms,
              (t_load + t_swap) * ms);
  std::printf("  compile (size/structure change): %.3f ms  -> total %.3f ms\n", t_compile * ms,
              (t_load + t_compile) * ms);
  return 0;
}
