// bench_linearize: engine::linearize on the lag chain (bench/lag_chain.h, n states,
// 3 n + 1 blocks, a sparse A: bidiagonal), by composition of local Jacobians (the default)
// at n = 1k, 10k, 100k, and by the dense route (global central differences) at 1k.
//
//   build/bench/bench_linearize [--dense-max N]     (dense route for every n <= N, default 1000)
//
// Each measurement runs in a child process of its own, so its peak memory (getrusage
// ru_maxrss) is its own. Columns: n, route, compile [s] (building and compiling the diagram),
// linearize [s], the child's peak RSS before linearize() (after compiling) and after it [MiB],
// the bytes of the four matrices as stored (sparse: values, row indices and column starts;
// dense: rows x columns doubles), and A's nonzeros. The composed and dense A are compared at
// the sizes both run.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/lag_chain.h"
#include "engine/analysis/linearize.h"
#include "engine/compiling/compile.h"
#include "engine/running/settings.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

long max_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;  // KiB on Linux
}

std::size_t stored_bytes(const Eigen::SparseMatrix<double>& m) {
  return static_cast<std::size_t>(m.nonZeros()) * (sizeof(double) + sizeof(int)) +
         static_cast<std::size_t>(m.outerSize() + 1) * sizeof(int);
}

struct Outcome {
  engine::LinearModel lm;
  double compile_s = 0, linearize_s = 0;
  long rss_before_kib = 0, rss_after_kib = 0;
};

Outcome measure(int n, engine::LinearizeRequest::Method method) {
  Outcome o;
  const auto t0 = Clock::now();
  auto d = bench::lag_chain(n, 5.0);
  d->settings.t_end = 1.0;
  d->settings.output_step = 0.1;
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = 1e-8;
  d->settings.atol = 1e-10;
  const auto cd = engine::compile(d);
  const engine::RunSettings rs = engine::resolve_settings(cd->source->settings, {}, "bench");
  o.compile_s = seconds_since(t0);
  engine::LinearizeRequest q;
  q.inputs = {"src.out"};
  q.outputs = {bench::lag_chain_last(n)};
  q.method = method;
  o.rss_before_kib = max_rss_kib();
  const auto t1 = Clock::now();
  o.lm = engine::linearize(cd, rs, q);
  o.linearize_s = seconds_since(t1);
  o.rss_after_kib = max_rss_kib();
  return o;
}

/// Runs `child` in a forked process and waits for it; false when it failed.
template <class F>
bool in_child(F&& child) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    return false;
  }
  if (pid == 0) {
    const int rc = child();
    std::fflush(stdout);
    _exit(rc);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void print_row(int n, const char* route, const Outcome& o) {
  const engine::LinearModel& m = o.lm;
  const bool sparse_route = std::strcmp(route, "compose") == 0;
  const std::size_t bytes =
      sparse_route ? stored_bytes(m.A) + stored_bytes(m.B) + stored_bytes(m.C) + stored_bytes(m.D)
                   : static_cast<std::size_t>(m.A.size() + m.B.size() + m.C.size() + m.D.size()) *
                         sizeof(double);
  std::printf("%7d  %-8s %8.3f %10.4f %8.1f %8.1f %14zu %10ld\n", n, route, o.compile_s,
              o.linearize_s, static_cast<double>(o.rss_before_kib) / 1024.0,
              static_cast<double>(o.rss_after_kib) / 1024.0, bytes,
              static_cast<long>(m.A.nonZeros()));
}

}  // namespace

int main(int argc, char** argv) {
  int dense_max = 1000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--dense-max") == 0 && i + 1 < argc) {
      dense_max = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_linearize [--dense-max N]\n");
      return 2;
    }
  }
  std::printf("lag chain x_i' = 5 (x_{i-1} - x_i), input src.out, output the last state\n");
  std::printf("%7s  %-8s %8s %10s %8s %8s %14s %10s\n", "n", "route", "compile", "linearize",
              "peak0", "peak1", "matrix bytes", "nnz(A)");
  bool ok = true;
  for (const int n : {1000, 10000, 100000}) {
    ok = in_child([n] {
           print_row(n, "compose", measure(n, engine::LinearizeRequest::Method::kCompose));
           return 0;
         }) && ok;
    if (n <= dense_max)
      ok = in_child([n] {
             const Outcome d = measure(n, engine::LinearizeRequest::Method::kDense);
             print_row(n, "dense", d);
             // the two routes agree (linear blocks: exact up to differencing rounding)
             const Outcome c = measure(n, engine::LinearizeRequest::Method::kCompose);
             const double diff = (Eigen::MatrixXd(c.lm.A) - Eigen::MatrixXd(d.lm.A)).cwiseAbs().maxCoeff();
             std::printf("         max |A_compose - A_dense| = %.3g\n", diff);
             return diff < 1e-8 ? 0 : 1;
           }) && ok;
  }
  return ok ? 0 : 1;
}
