// Cost of one block evaluation at 1k, 10k and 100k blocks: one
// right-hand side of a diagram of scalar primitives, through the execution plan (kernels)
// and through the generic calc functions, in ns per block.
//
// Diagrams (N blocks each, one Integrator):
//   chain: x -> Gain -> Sum(+, x) -> Gain -> Sum -> ... -> back into the Integrator
//   wide:  x -> N-2 Gains side by side -> one Sum of them all -> the Integrator
// Each RHS is timed as the median of 9 batches of calls (batch ~ 20 ms) in CPU time of the
// thread (CLOCK_THREAD_CPUTIME_ID: on a shared machine, wall time counts other processes'
// time slices too); the numbers stay indicative (caches are shared with the other processes).
//
// For comparison, in the same process, two hand-written loops over the chain's arithmetic
// (what the hardware needs, without any engine): "flat mem" keeps every block's output in an
// array and reads each input through an index array (the data flow of any plan over a signal
// buffer: a store and a dependent load per block); "flat reg" is the same arithmetic as one
// expression chain in registers (the latency of the multiply/add chain alone).
//
//   usage: bench_eval_scaling [N ...]      (default 1000 10000 100000)
// Prints a table and, last: ns per block (plan, chain) at the largest N / at the smallest: X

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "blocks/continuous/integrator.h"
#include "blocks/math/gain.h"
#include "blocks/math/sum.h"
#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/running/simulation.h"

namespace {

// CPU seconds of this thread.
double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::shared_ptr<engine::Diagram> chain(int n) {
  auto d = std::make_shared<engine::Diagram>("chain");
  d->add(std::make_unique<blocks::Integrator>("x", Eigen::VectorXd::Constant(1, 0.5)));
  std::string prev = "x.out";
  for (int i = 1; i < n; ++i) {
    const std::string id = "b" + std::to_string(i);
    if (i % 2) {
      d->add(std::make_unique<blocks::Gain>(id, 0.999));
      d->connect(prev, id + ".in");
    } else {
      d->add(std::make_unique<blocks::Sum>(id, "+-"));
      d->connect(prev, id + ".in1");
      d->connect("x.out", id + ".in2");
    }
    prev = id + ".out";
  }
  d->connect(prev, "x.in");
  return d;
}

std::shared_ptr<engine::Diagram> wide(int n) {
  auto d = std::make_shared<engine::Diagram>("wide");
  d->add(std::make_unique<blocks::Integrator>("x", Eigen::VectorXd::Constant(1, 0.5)));
  const int m = n - 2;
  d->add(std::make_unique<blocks::Sum>("sum", std::string(m, '+')));
  for (int i = 0; i < m; ++i) {
    const std::string id = "g" + std::to_string(i);
    d->add(std::make_unique<blocks::Gain>(id, -1.0 / m));
    d->connect("x.out", id + ".in");
    d->connect(id + ".out", "sum.in" + std::to_string(i + 1));
  }
  d->connect("sum.out", "x.in");
  return d;
}

// Median ns of one RHS.
double rhs_ns(const std::shared_ptr<const engine::CompiledDiagram>& cd, bool generic) {
  engine::SimSettings s;
  s.t_end = 1.0;
  s.output_step = 0.1;
  s.solver = "rk4";
  s.step = 0.01;
  engine::RunSettings rs = engine::resolve_settings(s, {}, "bench");
  rs.generic_calc = generic;
  engine::Simulation sim(cd, rs);
  std::vector<double> x{0.5}, xdot{0.0};
  sim.derivatives(0.0, x, xdot);
  int calls = 1;
  for (;;) {  // calibrate a ~20 ms batch
    const double t0 = cpu_now();
    for (int c = 0; c < calls; ++c) sim.derivatives(1e-9 * c, x, xdot);
    const double dt = cpu_now() - t0;
    if (dt > 0.02) break;
    calls *= 2;
  }
  std::vector<double> ns;
  for (int rep = 0; rep < 9; ++rep) {
    const double t0 = cpu_now();
    for (int c = 0; c < calls; ++c) sim.derivatives(1e-9 * c, x, xdot);
    ns.push_back((cpu_now() - t0) * 1e9 / calls);
  }
  std::nth_element(ns.begin(), ns.begin() + 4, ns.end());
  return ns[4];
}

// Median ns of one pass of the hand-written chain loops (see the header).
template <class F>
double loop_ns(F&& f) {
  int calls = 1;
  for (;;) {
    const double t0 = cpu_now();
    for (int c = 0; c < calls; ++c) f(c);
    const double dt = cpu_now() - t0;
    if (dt > 0.02) break;
    calls *= 2;
  }
  std::vector<double> ns;
  for (int rep = 0; rep < 9; ++rep) {
    const double t0 = cpu_now();
    for (int c = 0; c < calls; ++c) f(c);
    ns.push_back((cpu_now() - t0) * 1e9 / calls);
  }
  std::nth_element(ns.begin(), ns.begin() + 4, ns.end());
  return ns[4];
}

volatile double g_sink = 0;

// The chain's arithmetic (Gain 0.999, Sum "+-" of the previous output and x, alternating).
double flat_mem_ns(int n) {
  std::vector<double> y(static_cast<std::size_t>(n), 0.0);
  std::vector<int> in(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i) in[static_cast<std::size_t>(i)] = i - 1;
  return loop_ns([&](int c) {
    double* v = y.data();
    const int* u = in.data();
    v[0] = 0.5 + 1e-9 * c;
    for (int i = 1; i < n; ++i)
      v[i] = (i % 2) ? 0.999 * v[u[i]] : (0.0 + v[u[i]]) + -1.0 * v[0];
    g_sink = v[n - 1];
  });
}

double flat_reg_ns(int n) {
  return loop_ns([&](int c) {
    const double x = 0.5 + 1e-9 * c;
    double v = x;
    for (int i = 1; i < n; ++i) v = (i % 2) ? 0.999 * v : (0.0 + v) + -1.0 * x;
    g_sink = v;
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atoi(argv[i]));
  if (sizes.empty()) sizes = {1000, 10000, 100000};
  std::printf("%-6s %8s %14s %14s %14s %14s %14s %14s\n", "shape", "blocks", "plan ns/RHS",
              "plan ns/blk", "generic ns/blk", "generic/plan", "flat mem ns/b", "flat reg ns/b");
  double first = 0, last = 0;
  for (const char* shape : {"chain", "wide"}) {
    for (const int n : sizes) {
      const auto cd = engine::compile(std::string(shape) == "chain" ? chain(n) : wide(n));
      const double plan = rhs_ns(cd, false), generic = rhs_ns(cd, true);
      const int nb = cd->num_blocks();
      const bool is_chain = std::string(shape) == "chain";
      const double mem = is_chain ? flat_mem_ns(nb) / nb : 0;
      const double reg = is_chain ? flat_reg_ns(nb) / nb : 0;
      std::printf("%-6s %8d %14.0f %14.2f %14.2f %14.2f %14.2f %14.2f\n", shape, nb, plan,
                  plan / nb, generic / nb, generic / plan, mem, reg);
      std::fflush(stdout);
      if (std::string(shape) == "chain") {
        if (n == sizes.front()) first = plan / nb;
        if (n == sizes.back()) last = plan / nb;
      }
    }
  }
  std::printf("ns per block (plan, chain) at %d / at %d blocks: %.2f\n", sizes.back(),
              sizes.front(), last / first);
  return 0;
}
