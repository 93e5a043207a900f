// Benchmark (not a test): applying a parameter change to exp_7_3_line.xml (71 blocks) by the
// paths of blocksim::Model::set (engine/compiling/reinit.h), and loading chains of N params.
//   build/bench/bench_params [repetitions] [--chain N,N,...]
// Per change of loop.G3, CPU time (CLOCK_PROCESS_CPUTIME_ID) of:
//   fast path    reparameterize(): the dependents of loop.G3 evaluated again, their blocks made
//                again and swapped into a copy of the compiled model; no file read
//   reload path  load the files again with --set loop.G3=V (every attribute evaluated, every
//                block made), then reinitialize() (swap, no compile) or compile() anew
// Then the load of a file of N chained params (p_i = p_{i-1} + 1), which must stay linear.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "blocks/register_all.h"
#include "engine/compiling/compile.h"
#include "engine/compiling/reinit.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"

#ifndef BLOCKSIM_SOURCE_DIR
#define BLOCKSIM_SOURCE_DIR "."
#endif

namespace {

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string chain_text(int n) {
  std::string s = "<diagram name=\"chain\" t_end=\"1\" solver=\"rk4\" step=\"0.1\" output_step=\"0.1\">\n";
  s += "<param name=\"p0\" value=\"0\"/>\n";
  for (int i = 1; i < n; ++i)
    s += "<param name=\"p" + std::to_string(i) + "\" value=\"p" + std::to_string(i - 1) + " + 1\"/>\n";
  s += "<block id=\"src\" type=\"Constant\" value=\"1\"/>\n<block id=\"g\" type=\"Gain\" k=\"p" +
       std::to_string(n - 1) + "\"/>\n<connect from=\"src.out\" to=\"g.in\"/>\n</diagram>\n";
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 50;
  std::vector<int> chains{10000, 100000};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--chain") == 0 && i + 1 < argc) {
      chains.clear();
      for (char* p = argv[++i]; *p;) {
        chains.push_back(static_cast<int>(std::strtol(p, &p, 10)));
        if (*p == ',') ++p;
      }
    } else {
      reps = std::atoi(argv[i]);
    }
  }
  const std::string file = std::string(BLOCKSIM_SOURCE_DIR) + "/diagrams/cobot/exp_7_3_line.xml";
  engine::Registry reg;
  blocks::register_all(reg);
  engine::LoadOptions lo;
  lo.extra_tags = engine::kDiagramExtraTags;
  auto value = [](int k) { return std::to_string(5 + k % 10); };
  auto load = [&](int k) {
    lo.overrides = {{"loop.G3", value(k)}};
    return std::shared_ptr<engine::Diagram>(engine::load_diagram(file, reg, lo));
  };
  const auto base = engine::compile(load(0));
  double t_fast = 0, t_load = 0, t_swap = 0, t_compile = 0;
  int evaluated = 0, remade = 0;
  for (int k = 0; k < reps; ++k) {
    const double t0 = cpu_seconds();
    engine::ReinitReport fast;
    const auto quick = engine::reparameterize(*base, reg, "loop.G3", value(k + 1), &fast);
    const double t1 = cpu_seconds();
    const auto fresh = load(k + 1);
    const double t2 = cpu_seconds();
    engine::ReinitReport rep;
    const auto swapped = engine::reinitialize(*base, fresh, &rep);
    const double t3 = cpu_seconds();
    const auto compiled = engine::compile(fresh);
    const double t4 = cpu_seconds();
    if (!quick || !swapped || !compiled) {
      std::fprintf(stderr, "refused: %s%s\n", fast.why.c_str(), rep.why.c_str());
      return 1;
    }
    evaluated = fast.evaluated;
    remade = fast.blocks;
    t_fast += t1 - t0;
    t_load += t2 - t1;
    t_swap += t3 - t2;
    t_compile += t4 - t3;
  }
  const double ms = 1e3 / reps;
  std::printf("exp_7_3_line.xml, %d blocks, %d repetitions, CPU per change of loop.G3:\n",
              base->num_blocks(), reps);
  std::printf("  fast path (re-evaluate %d entries, remake %d blocks, no load): %.3f ms\n",
              evaluated, remade, t_fast * ms);
  std::printf("  reload path: load + evaluate everything: %.3f ms\n", t_load * ms);
  std::printf("    + re-initialise (swap, no compile): %.3f ms  -> total %.3f ms\n", t_swap * ms,
              (t_load + t_swap) * ms);
  std::printf("    + compile (size/structure change): %.3f ms  -> total %.3f ms\n", t_compile * ms,
              (t_load + t_compile) * ms);
  for (const int n : chains) {
    const std::string text = chain_text(n);
    const double t0 = cpu_seconds();
    const auto d = engine::load_diagram_text(text, "chain.xml", reg);
    const double t1 = cpu_seconds();
    std::printf("load of %d chained params: %.1f ms CPU (%.2f us per param)\n", n,
                (t1 - t0) * 1e3, (t1 - t0) * 1e6 / n);
  }
  return 0;
}
