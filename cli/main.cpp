// blocksim: command-line front end.
//
//   blocksim run FILE [--out DIR] [--set name=value]... [--t-end T] [--solver S] [--rtol R]
//                [--atol A] [--max-step H] [--step H] [--output-step H] [--log ADDR[=NAME]]...
//                [--quiet]
//   blocksim check FILE [--set name=value]...
//   blocksim blocks [TYPE]
//   blocksim graph FILE [--set name=value]... [-o FILE.dot]
//
// Exit status: 0 success, 1 diagram error (load/compile/settings), 2 usage error,
// 3 simulation failed (partial results written and marked incomplete), 130 interrupted.

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "blocks/register_all.h"
#include "cli/options.h"
#include "engine/compile.h"
#include "engine/output.h"
#include "engine/simulation.h"
#include "engine/xml_loader.h"

namespace {

std::atomic<bool> g_stop{false};

void on_sigint(int) { g_stop.store(true); }

constexpr const char* kUsage = R"(usage:
  blocksim run FILE [options]      simulate; write DIR/<name>.csv and DIR/<name>.json
  blocksim check FILE [--set ...]  validate; print the flattened blocks and execution order
  blocksim blocks [TYPE | --list]  block library reference (ports, parameters, equations)
  blocksim graph FILE [-o OUT]     Graphviz DOT of the flattened diagram
  blocksim --version | --help

run options:
  --out DIR            output directory (default: results)
  --set NAME=VALUE     override a top-level <param> (repeatable; VALUE is an expression)
  --t-end T            end time [s]
  --solver S           cvode-bdf | cvode-adams | rk4 | euler
  --rtol R, --atol A   tolerances (CVODE)
  --max-step H         largest CVODE step [s] (0: unlimited)
  --step H             fixed step [s] (rk4, euler)
  --restart P          CVODE at discontinuities: always | reuse | auto (default reuse)
  --linear-solver L    CVODE's linear solver: auto | dense | klu | band (default auto)
  --output-step H      logging interval [s]
  --log ADDR[=NAME]    log one more signal, e.g. --log f.out=force (repeatable)
  --quiet              no progress bar
)";

struct Loaded {
  std::shared_ptr<engine::Diagram> diagram;
  std::shared_ptr<const engine::CompiledDiagram> compiled;
};

Loaded load_and_compile(const cli::Options& o, const engine::Registry& reg) {
  engine::LoadOptions lo;
  lo.overrides = o.sets;
  lo.extra_tags = cli::extra_tags();
  Loaded l;
  l.diagram = std::shared_ptr<engine::Diagram>(engine::load_diagram(o.file, reg, lo));
  std::vector<engine::LogRequest> extra;
  for (const auto& [addr, name] : o.logs) extra.push_back({addr, name, {"--log", 0, 0}});
  l.compiled = engine::compile(l.diagram, extra);
  return l;
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

void progress_bar(double t, double t_end) {
  const int width = 40;
  const double f = t_end > 0 ? std::min(1.0, t / t_end) : 1.0;
  const int filled = static_cast<int>(f * width);
  std::fprintf(stderr, "\r[%s%s] %5.1f%%  t = %.4g s", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), 100.0 * f, t);
  std::fflush(stderr);
}

int cmd_run(const cli::Options& o, const engine::Registry& reg) {
  Loaded l = load_and_compile(o, reg);
  const engine::RunSettings settings =
      engine::resolve_settings(l.diagram->settings, o.settings, o.file);
  cli::before_run(o, *l.diagram, *l.compiled);
  const std::string dir = o.out.value_or("results");
  std::filesystem::create_directories(dir);
  const std::string base = (std::filesystem::path(dir) / stem(o.file)).string();

  engine::Simulation sim(l.compiled, settings);
  const bool tty = isatty(fileno(stderr)) && !o.quiet;
  if (tty) sim.set_progress(progress_bar);
  std::signal(SIGINT, on_sigint);
  sim.set_stop_flag(&g_stop);
  engine::RunResult r = sim.run();
  if (tty) std::fprintf(stderr, "\n");

  engine::MetadataExtras extras;
  std::string cmdline;
  for (const auto& a : o.argv) cmdline += (cmdline.empty() ? "" : " ") + a;
  extras.push_back({"command", cmdline});
  for (const auto& [k, v] : o.sets) extras.push_back({"set " + k, v});
  // Results first, metadata last: the metadata records what was written.
  engine::write_file_atomic(base + ".csv", engine::csv_text(r.log));
  engine::write_file_atomic(base + ".json", engine::metadata_json(*l.compiled, r, extras));
  cli::after_run(o, *l.diagram, *l.compiled, r, base);

  if (!r.completed) {
    std::cerr << "blocksim: " << r.error->what() << "\n";
    std::cerr.precision(10);
    std::cerr << "blocksim: results are INCOMPLETE (t = " << r.t_reached << " of "
              << settings.t_end << " s, " << r.log.rows() << " rows): " << base << ".csv, "
              << base << ".json\n";
    return r.interrupted ? 130 : 3;
  }
  if (!o.quiet) {
    std::cout << "wrote " << base << ".csv (" << r.log.rows() << " rows, " << r.log.cols()
              << " columns) and " << base << ".json in " << r.stats.wall_seconds << " s ("
              << r.stats.solver.steps << " steps, " << r.stats.solver.rhs_evals
              << " rhs evaluations)\n";
  }
  return 0;
}

int cmd_check(const cli::Options& o, const engine::Registry& reg) {
  Loaded l = load_and_compile(o, reg);
  std::cout << l.compiled->describe();
  for (const auto& w : cli::check_warnings(*l.diagram, *l.compiled)) std::cout << "warning: " << w << "\n";
  try {
    const engine::RunSettings s = engine::resolve_settings(l.diagram->settings, o.settings, o.file);
    std::cout << "\nrun settings: t_end " << s.t_end << " s, output_step " << s.output_step
              << " s, solver " << s.solver.method;
    if (s.solver.method.rfind("cvode", 0) == 0)
      std::cout << ", rtol " << s.solver.rtol << ", atol " << s.solver.atol << ", max_step "
                << (s.solver.max_step > 0 ? std::to_string(s.solver.max_step) : "unlimited");
    else
      std::cout << ", step " << s.solver.fixed_step;
    std::cout << "\n";
  } catch (const engine::DiagramError& e) {
    std::cout << "\nrun settings incomplete (fine for a subsystem file):\n" << e.what() << "\n";
  }
  std::cout << "ok\n";
  return 0;
}

int cmd_graph(const cli::Options& o, const engine::Registry& reg) {
  Loaded l = load_and_compile(o, reg);
  const std::string dot = l.compiled->to_dot();
  if (o.out) {
    engine::write_file_atomic(*o.out, dot);
  } else {
    std::cout << dot;
  }
  return 0;
}

int cmd_blocks(const cli::Options& o, const engine::Registry& reg) {
  if (!o.file.empty()) {
    const auto* e = reg.find(o.file);
    if (!e) {
      std::cerr << "blocksim: unknown block type '" << o.file << "'";
      const auto s = reg.suggestions(o.file);
      if (!s.empty()) std::cerr << " (did you mean '" << s.front() << "'?)";
      std::cerr << "\n";
      return 2;
    }
    std::cout << engine::format_doc(e->doc);
    return 0;
  }
  std::map<std::string, std::vector<std::string>> by_category;
  for (const auto& t : reg.types()) by_category[reg.find(t)->doc.category].push_back(t);
  if (o.list) {
    for (const auto& [cat, types] : by_category)
      for (const auto& t : types)
        std::cout << cat << "\t" << t << "\t" << reg.find(t)->doc.summary << "\n";
    return 0;
  }
  for (const auto& [cat, types] : by_category) {
    std::cout << "== " << cat << " ==\n";
    for (const auto& t : types) std::cout << engine::format_doc(reg.find(t)->doc) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Options o;
  try {
    o = cli::parse(argc, argv);
  } catch (const cli::UsageError& e) {
    std::cerr << "blocksim: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  if (o.command == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (o.command == "version") {
    std::cout << "blocksim 0.1.0\n";
    return 0;
  }
  engine::Registry reg;
  blocks::register_all(reg);
  try {
    if (o.command == "run") return cmd_run(o, reg);
    if (o.command == "check") return cmd_check(o, reg);
    if (o.command == "graph") return cmd_graph(o, reg);
    if (o.command == "blocks") return cmd_blocks(o, reg);
  } catch (const engine::DiagramError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "blocksim: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "blocksim: unknown command '" << o.command << "'\n\n" << kUsage;
  return 2;
}
