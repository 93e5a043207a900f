// Scaling benchmark: load (XML text -> Diagram), compile, one right-hand side and peak memory
// for generated diagrams of 1k, 10k and 100k blocks, and the growth ratios t(10N)/t(N).
//
// Diagrams (N blocks each, generated as XML text in memory, loaded with the full registry):
//   chain   Sine -> Gain -> Gain -> ... -> Gain -> Integrator     (depth N, inherited shapes)
//   wide    N/2 independent pairs Integrator <-> Gain, x' = -a x  (attributes are expressions
//           over <param>s, so the expression path is measured too)
//   subsys  the chain, its Gains grouped 10 to an inline <subsystem> with an inport and an
//           outport (addresses resolved through 2 levels)
//
// Each (diagram, N) runs in its own child process, so the peak resident set size
// (getrusage ru_maxrss) is that of one diagram; times are the best of --reps runs, in CPU
// seconds of the process (the machine may be shared; wall seconds of load + compile too).
// Columns: load, compile (s); one RHS (Simulation::derivatives, µs) and ns per block; RSS (MB);
// `first`: load + compile of the first run in the process (CPU s), after a warm-up run of the
// same diagram at 100 blocks (so code, registry and parser set-up are warm, memory is not).
//
// Two growth ratios, because they answer different questions. Best of reps: later runs reuse
// heap memory the process has already mapped and touched, which a 10k diagram (~25 MB) gets
// back warm and a 100k one (~250 MB, beyond the last-level cache, heap trimmed) does not.
// First run: both sizes start from fresh memory, as `blocksim run` on a file does.
//
//   bench_scaling [--sizes 1000,10000,100000] [--diagrams chain,wide,subsys] [--reps 3]
//                 [--rhs-calls K]   (default: 2e7 / N, at least 5; 0 skips the RHS column)
//                 [--in-process 1]  (no child processes, for profilers such as heaptrack; the
//                                    RSS column is then the peak so far of the one process)
//
// Last line: the largest growth ratio of load + compile between consecutive sizes
// (linear-time: about 10 for a tenfold size).

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "blocks/register_all.h"
#include "engine/compiling/compile.h"
#include "engine/model/registry.h"
#include "engine/running/simulation.h"
#include "engine/loading/xml_loader.h"

namespace {

constexpr const char* kRoot =
    "<diagram name=\"scaling\" t_end=\"1\" output_step=\"0.1\" solver=\"rk4\" step=\"0.01\">\n";

std::string chain(int n) {
  std::string x = kRoot;
  x += "  <block id=\"src\" type=\"Sine\" amplitude=\"1\" frequency=\"1\"/>\n";
  std::string prev = "src.out";
  for (int i = 1; i <= n - 2; ++i) {
    const std::string id = "g" + std::to_string(i);
    x += "  <block id=\"" + id + "\" type=\"Gain\" k=\"1.0001\"/>\n";
    x += "  <connect from=\"" + prev + "\" to=\"" + id + ".in\"/>\n";
    prev = id + ".out";
  }
  x += "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n";
  x += "  <connect from=\"" + prev + "\" to=\"x.in\"/>\n";
  x += "  <log signal=\"x.out\" name=\"x\"/>\n</diagram>\n";
  return x;
}

std::string wide(int n) {
  std::string x = kRoot;
  x += "  <param name=\"a\" value=\"0.5\"/>\n  <param name=\"x_init\" value=\"2*a\"/>\n";
  for (int i = 1; i <= n / 2; ++i) {
    const std::string s = std::to_string(i);
    x += "  <block id=\"x" + s + "\" type=\"Integrator\" x0=\"x_init\"/>\n";
    x += "  <block id=\"k" + s + "\" type=\"Gain\" k=\"-a\"/>\n";
    x += "  <connect from=\"x" + s + ".out\" to=\"k" + s + ".in\"/>\n";
    x += "  <connect from=\"k" + s + ".out\" to=\"x" + s + ".in\"/>\n";
  }
  x += "  <log signal=\"x1.out\" name=\"x1\"/>\n</diagram>\n";
  return x;
}

std::string subsys(int n) {
  std::string x = kRoot;
  x += "  <block id=\"src\" type=\"Sine\" amplitude=\"1\" frequency=\"1\"/>\n";
  std::string prev = "src.out";
  const int gains = n - 2;
  for (int first = 1, s = 1; first <= gains; first += 10, ++s) {
    const std::string sid = "s" + std::to_string(s);
    x += "  <subsystem id=\"" + sid + "\">\n    <inport name=\"u\"/>\n";
    std::string inner = "u";
    for (int i = first; i < first + 10 && i <= gains; ++i) {
      const std::string id = "g" + std::to_string(i);
      x += "    <block id=\"" + id + "\" type=\"Gain\" k=\"1.0001\"/>\n";
      x += "    <connect from=\"" + inner + "\" to=\"" + id + ".in\"/>\n";
      inner = id + ".out";
    }
    x += "    <outport name=\"y\" from=\"" + inner + "\"/>\n  </subsystem>\n";
    x += "  <connect from=\"" + prev + "\" to=\"" + sid + ".u\"/>\n";
    prev = sid + ".y";
  }
  x += "  <block id=\"x\" type=\"Integrator\" x0=\"0\"/>\n";
  x += "  <connect from=\"" + prev + "\" to=\"x.in\"/>\n";
  x += "  <log signal=\"x.out\" name=\"x\"/>\n</diagram>\n";
  return x;
}

struct Result {
  double load = 1e300, compile = 1e300, rhs = 1e300;  // CPU s
  double wall = 1e300;                                // wall s of load + compile
  double first = 0;                                   // CPU s of the first load + compile
  int blocks = 0, states = 0;
  long rss_kb = 0;
  char error[256] = "";
};

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string generate(const std::string& kind, int n) {
  return kind == "chain" ? chain(n) : kind == "wide" ? wide(n) : subsys(n);
}

Result measure(const std::string& kind, int n, int reps, int rhs_calls) {
  Result r;
  try {
    const std::string text = generate(kind, n);
    engine::Registry registry;
    blocks::register_all(registry);
    std::shared_ptr<const engine::CompiledDiagram> cd;
    // warm-up: the same code paths at 100 blocks
    cd = engine::compile(engine::load_diagram_text(generate(kind, 100), kind + ".xml", registry));
    for (int rep = 0; rep < reps; ++rep) {
      cd.reset();
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = cpu_now();
      std::shared_ptr<engine::Diagram> d =
          engine::load_diagram_text(text, kind + ".xml", registry);
      const double c1 = cpu_now();
      cd = engine::compile(std::move(d));
      const double c2 = cpu_now();
      r.wall = std::min(r.wall, seconds_since(w0));
      r.load = std::min(r.load, c1 - c0);
      r.compile = std::min(r.compile, c2 - c1);
      if (rep == 0)
        r.first = c2 - c0;
    }
    r.blocks = cd->num_blocks();
    r.states = cd->tables.num_x;
    if (rhs_calls != 0) {
      engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "bench"));
      std::vector<double> x(r.states, 0.5), xdot(r.states);
      sim.derivatives(0.1, x, xdot);  // first call prepares the buffers
      const int calls = rhs_calls > 0 ? rhs_calls : std::max(5, 20'000'000 / n);
      for (int rep = 0; rep < 3; ++rep) {
        const double c0 = cpu_now();
        for (int c = 0; c < calls; ++c) sim.derivatives(0.1 + 1e-9 * c, x, xdot);
        r.rhs = std::min(r.rhs, (cpu_now() - c0) / calls);
      }
    }
  } catch (const std::exception& e) {
    std::snprintf(r.error, sizeof r.error, "%s", e.what());
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  r.rss_kb = ru.ru_maxrss;
  return r;
}

// Runs measure() in a child process (its own peak RSS); the result comes back through a pipe.
Result measure_in_child(const std::string& kind, int n, int reps, int rhs_calls) {
  int fd[2];
  if (pipe(fd) != 0) {
    std::perror("pipe");
    std::exit(1);
  }
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Result r = measure(kind, n, reps, rhs_calls);
    const ssize_t w = write(fd[1], &r, sizeof r);
    _exit(w == static_cast<ssize_t>(sizeof r) ? 0 : 1);
  }
  close(fd[1]);
  Result r;
  const ssize_t got = read(fd[0], &r, sizeof r);
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != static_cast<ssize_t>(sizeof r))
    std::snprintf(r.error, sizeof r.error, "child process failed (status %d)", status);
  return r;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b <= s.size()) {
    const std::size_t e = std::min(s.find(',', b), s.size());
    if (e > b) out.push_back(s.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes{1000, 10000, 100000};
  std::vector<std::string> kinds{"chain", "wide", "subsys"};
  int reps = 3;
  int rhs_calls = -1;
  bool in_process = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string opt = argv[i], val = argv[i + 1];
    if (opt == "--sizes") {
      sizes.clear();
      for (const auto& s : split(val)) sizes.push_back(std::atoi(s.c_str()));
    } else if (opt == "--diagrams") {
      kinds = split(val);
    } else if (opt == "--rhs-calls") {
      rhs_calls = std::max(0, std::atoi(val.c_str()));
    } else if (opt == "--in-process") {
      in_process = std::atoi(val.c_str()) != 0;
    } else if (opt == "--reps") {
      reps = std::max(1, std::atoi(val.c_str()));
    } else {
      std::fprintf(stderr,
                   "usage: %s [--sizes 1000,10000,100000] [--diagrams chain,wide,subsys] "
                   "[--reps 3] [--rhs-calls K] [--in-process 1]\n",
                   argv[0]);
      return 2;
    }
  }
  long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  std::printf("bench_scaling: %ld CPUs online, best of %d; CPU s (wall s for load+compile), "
              "one RHS in us, peak RSS in MB\n", cpus, reps);
  std::printf("%-7s %7s %7s %9s %9s %9s %9s %9s %9s %9s %8s\n", "diagram", "blocks", "states",
              "load", "compile", "load+comp", "wall", "first", "rhs_us", "ns/block", "rss_MB");
  double worst_ratio = 0, worst_first = 0;
  std::string worst, worst_first_at;
  for (const auto& kind : kinds) {
    double prev_total = 0, prev_first = 0;
    int prev_n = 0;
    std::vector<std::string> ratios;
    for (int n : sizes) {
      const Result r = in_process ? measure(kind, n, reps, rhs_calls)
                                  : measure_in_child(kind, n, reps, rhs_calls);
      if (r.error[0]) {
        std::printf("%-7s %7d  error: %s\n", kind.c_str(), n, r.error);
        prev_total = 0;
        continue;
      }
      const double total = r.load + r.compile;
      char rhs[2][32] = {"-", "-"};
      if (rhs_calls != 0) {
        std::snprintf(rhs[0], sizeof rhs[0], "%.1f", r.rhs * 1e6);
        std::snprintf(rhs[1], sizeof rhs[1], "%.1f", r.rhs * 1e9 / r.blocks);
      }
      std::printf("%-7s %7d %7d %9.4f %9.4f %9.4f %9.4f %9.4f %9s %9s %8.1f\n", kind.c_str(),
                  r.blocks, r.states, r.load, r.compile, total, r.wall, r.first, rhs[0], rhs[1],
                  r.rss_kb / 1024.0);
      if (prev_total > 0) {
        const double ratio = total / prev_total, first = r.first / prev_first;
        char buf[256], at[96];
        std::snprintf(at, sizeof at, "t(%d)/t(%d)", n, prev_n);
        std::snprintf(buf, sizeof buf, "%s = %.1f (first run: %.1f)", at, ratio, first);
        ratios.push_back(buf);
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst = kind + " " + at;
        }
        if (first > worst_first) {
          worst_first = first;
          worst_first_at = kind + " " + at;
        }
      }
      prev_total = total;
      prev_first = r.first;
      prev_n = n;
    }
    for (const auto& s : ratios) std::printf("  %s load+compile growth: %s\n", kind.c_str(), s.c_str());
  }
  std::printf("largest load+compile growth ratio: %.1f (%s); first run: %.1f (%s)\n", worst_ratio,
              worst.c_str(), worst_first, worst_first_at.c_str());
  return 0;
}
