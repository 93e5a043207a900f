// blocksim: command-line front end. The commands and their options are the tables of
// cli/options.cpp (`blocksim --help`, `blocksim COMMAND --help`).
//
// Exit status: 0 success, 1 diagram error (load/compile/settings), 2 usage error,
// 3 simulation failed (partial results written and marked incomplete), 130 interrupted.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <exception>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "blocks/register_all.h"
#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include <fstream>
#include <sstream>

#include "engine/output/mat_output.h"
#include "cli/animate_cmd.h"
#include "cli/bode_cmd.h"
#include "cli/draw.h"
#include "cli/linearize_cmd.h"
#include "cli/model_options.h"
#include "cli/options.h"
#include "cli/reference.h"
#include "cli/report.h"
#include "cli/rerun.h"
#include "cli/sweep_cmd.h"
#include "cli/trim_cmd.h"
#include "plot/overlay.h"
#include "engine/compiling/compile.h"
#include "engine/loading/datasheet.h"
#include "engine/loading/plugins.h"
#include "engine/infra/file_read.h"
#include "engine/output/output.h"
#include "engine/loading/parameters.h"
#include "engine/output/run_record.h"
#include "engine/running/simulation.h"

namespace {

std::atomic<bool> g_stop{false};

void on_sigint(int) { g_stop.store(true); }

// Load and compile through the library (blocksim::Model), as Python and C++ users do.
blocksim::Model load_and_compile(const cli::Options& o) {
  return blocksim::Model::load(o.file, cli::model_options(o));
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

// Default base name of a run's files (blocksim/sweep.h, shared with `blocksim sweep`).
using blocksim::default_run_name;

void progress_bar(double t, double t_end) {
  const int width = 40;
  const double f = t_end > 0 ? std::min(1.0, t / t_end) : 1.0;
  const int filled = static_cast<int>(f * width);
  std::fprintf(stderr, "\r[%s%s] %5.1f%%  t = %.4g s", std::string(filled, '#').c_str(),
               std::string(width - filled, ' ').c_str(), 100.0 * f, t);
  std::fflush(stderr);
}

int cmd_run(const cli::Options& o) {
  const blocksim::Model m = load_and_compile(o);
  const engine::RunSettings settings =
      engine::resolve_settings(m.diagram().settings, o.settings, o.file);
  cli::before_run(o, m.diagram(), *m.compiled());
  const std::string dir = o.out.value_or("results");
  std::filesystem::create_directories(dir);
  const std::string run_name = o.run_name.value_or(default_run_name(o.file, o.sets));
  const std::string base = (std::filesystem::path(dir) / run_name).string();
  const std::string start_time = engine::utc_now_iso8601();
  if (o.format != "csv")  // refused before the run: the plugin is loaded here
    if (const std::string why = engine::mat_unavailable(); !why.empty())
      throw std::runtime_error("--format " + o.format + ": " + why);

  engine::Simulation sim(m.compiled(), settings);
  std::string initial_sha256;  // recorded, so that `blocksim rerun` starts from the same point
  if (o.initial) {  // --initial OP.json: its states replace the diagram's initial values
    const engine::OperatingPoint op = cli::read_operating_point(*o.initial);
    initial_sha256 = engine::file_sha256(*o.initial);
    const auto [x0, xd0] = engine::initial_state_of(*m.compiled(), op, *o.initial);
    sim.set_initial_state(x0, xd0);
    if (!op.inputs.empty()) {
      std::string names;
      for (const auto& [a, v] : op.inputs) names += (names.empty() ? "" : ", ") + a;
      std::cerr << "warning: " << *o.initial << ": its inputs (" << names
                << ") are not applied: a run has no input points; give the diagram's sources "
                   "those values (e.g. with --set) to hold the point\n";
    }
  }
  // Refused before the run: an output above the cap (--max-output), then a CSV above the free
  // disk space (CsvStream).
  engine::check_output_cap(sim.columns(), sim.time_grid().rows(), m.options().max_output_bytes,
                           settings.loc);
  // From here on a temporary file exists: Ctrl-C and SIGTERM (a batch scheduler's time limit,
  // `kill`) stop the run, which then writes what it has, instead of ending the process.
  std::signal(SIGINT, on_sigint);
  std::signal(SIGTERM, on_sigint);
  // CSV rows stream to a temporary DIR/<name>.csv.<pid>-<n>.part as they are produced; the
  // figures read the CSV, so with --format csv no row is kept in memory. A .mat is written at
  // the end from the in-memory log, so --format mat or both keep it (refused before the run
  // when it cannot fit in memory).
  std::optional<engine::CsvStream> csv;
  if (o.format != "mat") {
    csv.emplace(base + ".csv", sim.columns(), sim.time_grid().rows(), settings.loc);
    sim.set_row_sink(&*csv);
  }
  sim.set_keep_log(o.format != "csv");
  const bool tty = isatty(fileno(stderr)) && !o.quiet;
  if (tty) sim.set_progress(progress_bar);
  sim.set_stop_flag(&g_stop);
  engine::RunResult r = sim.run();
  if (tty) std::fprintf(stderr, "\n");

  engine::MetadataExtras extras;
  std::string cmdline;
  for (const auto& a : o.argv) cmdline += (cmdline.empty() ? "" : " ") + a;
  extras.push_back({"command", cmdline});
  engine::RecordInfo info;
  info.run_name = run_name;
  info.start_time = start_time;
  info.argv.assign(o.argv.begin() + (o.argv.empty() ? 0 : 1), o.argv.end());
  info.overrides = o.sets;
  if (o.initial) {
    info.initial = *o.initial;
    info.initial_sha256 = initial_sha256;
  }
  auto fields = engine::record_fields(m.diagram(), info);
  // The JSON names the CSV it belongs to by its SHA-256 (engine/output/output.h).
  if (csv) {
    csv->finish();
    fields.emplace_back("csv_sha256", engine::json_string(engine::file_sha256(csv->part())));
  }
  const std::string json = engine::metadata_json(*m.compiled(), r, extras, fields);
  std::exception_ptr mat_error;
  if (o.format != "csv") {
    std::vector<std::pair<std::string, std::string>> rec{
        {"diagram", m.compiled()->file}, {"name", m.compiled()->name}, {"run_name", run_name},
        {"blocksim_version", engine::blocksim_version()},
        {"source_commit", engine::blocksim_source_commit()}, {"start_time", start_time},
        {"completed", r.completed ? "true" : "false"}, {"solver", settings.solver.method}};
    std::string ov;
    for (const auto& [k, v] : o.sets) ov += (ov.empty() ? "" : "; ") + k + "=" + v;
    rec.emplace_back("overrides", ov);
    rec.emplace_back("json", json);
    try {
      engine::write_mat(base + ".mat", *m.compiled(), r.log, rec);
    } catch (const std::exception&) {  // the CSV and JSON are still written: nothing is lost
      mat_error = std::current_exception();
    }
  }
  // Both files written under temporary names, then renamed together under the directory's
  // lock, results first, metadata last: a reader never sees this CSV with another run's JSON.
  std::vector<std::pair<std::string, std::string>> commit;
  if (csv) commit.emplace_back(csv->part(), base + ".csv");
  try {
    commit.emplace_back(engine::write_part(base + ".json", json), base + ".json");
    engine::commit_parts(commit);
  } catch (const std::exception& e) {
    if (!mat_error) throw;
    try {  // both failed (an unwritable folder): say why for each
      std::rethrow_exception(mat_error);
    } catch (const std::exception& m) {
      throw std::runtime_error(std::string(e.what()) + "\nblocksim: " + m.what());
    }
  }
  if (csv) csv->committed();
  if (mat_error) std::rethrow_exception(mat_error);
  cli::after_run(o, m.diagram(), *m.compiled(), r, base);
  // 1: a render failed; 130: Ctrl-C during a render. The CSV and JSON are written either way.
  const int animations = cli::render_animations(o, m.diagram(), r, base, &g_stop);

  if (!r.completed) {
    std::cerr << "blocksim: " << r.error->what() << "\n";
    std::cerr.precision(10);
    std::cerr << "blocksim: results are INCOMPLETE (t = " << r.t_reached << " of "
              << settings.t_end << " s, " << r.log.rows() << " rows): " << base << ".csv, "
              << base << ".json\n";
    return r.interrupted || animations == 130 ? 130 : 3;
  }
  if (!o.quiet) {
    const std::string data = o.format == "csv"   ? base + ".csv"
                             : o.format == "mat" ? base + ".mat"
                                                 : base + ".csv, " + base + ".mat";
    std::cout << "wrote " << data << " (" << r.log.rows() << " rows, " << r.log.cols()
              << " columns) and " << base << ".json in " << r.stats.wall_seconds << " s ("
              << r.stats.solver.steps << " steps, " << r.stats.solver.rhs_evals
              << " rhs evaluations)\n";
  }
  return animations;
}

int cmd_check(const cli::Options& o) {
  const blocksim::Model m = load_and_compile(o);
  if (!m.free_inputs().empty()) {
    std::cout << "free inputs (inports of this subsystem file, bound to zero placeholders):";
    for (const auto& n : m.free_inputs()) std::cout << " " << n;
    std::cout << "\n\n";
  }
  std::cout << m.compiled()->describe();
  for (const auto& w : cli::check_warnings(m.diagram(), *m.compiled())) std::cout << "warning: " << w << "\n";
  try {
    const engine::RunSettings s = engine::resolve_settings(m.diagram().settings, o.settings, o.file);
    std::cout << "\nrun settings: t_end " << s.t_end << " s, output_step " << s.output_step
              << " s, solver " << s.solver.method;
    const solvers::SolverInfo* info = solvers::find_solver(s.solver.method);
    if (info && info->adaptive())
      std::cout << ", rtol " << s.solver.rtol << ", atol " << s.solver.atol << ", max_step "
                << (s.solver.max_step > 0 ? engine::format_double(s.solver.max_step)
                                          : "unlimited");
    else
      std::cout << ", step " << s.solver.fixed_step;
    std::cout << "\n";
  } catch (const engine::DiagramError& e) {
    std::cout << "\nrun settings incomplete (fine for a subsystem file):\n" << e.what() << "\n";
  }
  std::cout << "ok\n";
  return 0;
}

// `blocksim params FILE`: one row per settable path.
int cmd_params(const cli::Options& o) {
  const auto d = blocksim::Model::read(o.file, cli::model_options(o));
  std::vector<std::vector<std::string>> rows{{"path", "value", "unit", "type", "defined", "feeds"}};
  for (const auto& e : d->parameters->entries()) {
    std::string value = e.value;
    if (value.size() > 40) value = value.substr(0, 37) + "...";
    std::string where = e.defined.str();
    if (e.origin == "--set") where += " (--set)";
    else if (e.set_at.known()) where += " (set at " + e.set_at.str() + ")";
    std::string feeds;
    for (const auto& f : e.feeds) feeds += (feeds.empty() ? "" : ", ") + f;
    rows.push_back({e.path, value, e.unit.empty() ? "-" : e.unit, e.type.empty() ? "-" : e.type,
                    where, feeds.empty() ? "-" : feeds});
  }
  std::vector<std::size_t> w(6, 0);
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) w[c] = std::max(w[c], r[c].size());
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c)
      line += r[c] + (c + 1 < r.size() ? std::string(w[c] - r[c].size() + 2, ' ') : "");
    std::cout << line << "\n";
  }
  return 0;
}

int cmd_graph(const cli::Options& o) {
  const blocksim::Model m = load_and_compile(o);
  const std::string dot = m.compiled()->to_dot();
  if (o.out) {
    engine::write_file_atomic(*o.out, dot);
  } else {
    std::cout << dot;
  }
  return 0;
}

int cmd_draw(const cli::Options& o) {
  const blocksim::Model m = load_and_compile(o);
  const std::string out = o.out.value_or(stem(o.file) + ".svg");
  cli::render_dot(cli::draw_dot(m.diagram(), *m.compiled(), o.depth), out);
  if (!o.quiet) {
    std::cout << "wrote " << out;
    if (!m.free_inputs().empty()) std::cout << " (" << m.free_inputs().size() << " free inputs)";
    std::cout << "\n";
  }
  return 0;
}

int cmd_plot(const cli::Options& o) {
  plot::Overlay ov;
  ov.csvs = o.files;
  ov.labels = o.labels;
  ov.x = o.x.value_or("t");
  ov.ys = o.ys;
  ov.title = o.title.value_or("");
  ov.xlabel = o.xlabel;
  ov.ylabel = o.ylabel;
  plot::render_overlay(ov, *o.out);
  if (!o.quiet) std::cout << "wrote " << *o.out << "\n";
  return 0;
}

int cmd_blocks(const cli::Options& o) {
  engine::Registry reg;
  blocks::register_all(reg);
  for (const auto& file : o.plugins) {  // --plugin: their types are listed with the built-in ones
    try {
      engine::add_plugin_types(reg, *engine::load_block_plugin(file));
    } catch (const engine::PluginError& e) {
      std::cerr << "--plugin: " << e.what() << "\n";
      return 1;
    }
  }
  if (!o.file.empty()) {
    const auto* e = reg.find(o.file);
    if (!e) {
      std::cerr << "blocksim: unknown block type '" << o.file << "'";
      const auto s = reg.suggestions(o.file);
      if (!s.empty()) std::cerr << " (did you mean '" << s.front() << "'?)";
      std::cerr << "\n";
      return 2;
    }
    std::cout << engine::format_datasheet(reg, o.file);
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
    for (const auto& t : types) std::cout << engine::format_datasheet(reg, t) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cli::Options o;
  try {
    o = cli::parse(argc, argv);
  } catch (const cli::UsageError& e) {
    std::cerr << "blocksim: " << e.what() << "\n\n" << cli::short_usage(e.command);
    return 2;
  }
  if (o.command == "help") {
    if (!o.help_format.empty()) {  // help --format markdown | man | bash
      std::cout << cli::reference(o.help_format);
      return 0;
    }
    std::cout << (o.help_command.empty() ? cli::help_text() : cli::command_help(o.help_command));
    return 0;
  }
  if (o.command == "version") {
    std::cout << "blocksim " << engine::blocksim_version() << "\n";  // the CMake project version
    return 0;
  }
  try {
    if (o.command == "plot") return cmd_plot(o);
    if (o.command == "animate") {
      std::signal(SIGINT, on_sigint);  // Ctrl-C stops the render between frames
      std::signal(SIGTERM, on_sigint);
      return cli::cmd_animate(o, g_stop);
    }
    if (o.command == "run") return cmd_run(o);
    if (o.command == "check") return cmd_check(o);
    if (o.command == "graph") return cmd_graph(o);
    if (o.command == "params") return cmd_params(o);
    if (o.command == "rerun") return cli::cmd_rerun(o, cmd_run);
    if (o.command == "draw") return cmd_draw(o);
    if (o.command == "sweep") {
      std::signal(SIGINT, on_sigint);
      std::signal(SIGTERM, on_sigint);  // a batch scheduler's time limit: stop as on Ctrl-C
      return cli::cmd_sweep(o, g_stop);
    }
    if (o.command == "sweep-merge") return cli::cmd_sweep_merge(o);
    if (o.command == "report") return cli::cmd_report(o);
    if (o.command == "blocks") return cmd_blocks(o);
    if (o.command == "linearize") return cli::cmd_linearize(o);
    if (o.command == "bode") return cli::cmd_bode(o);
    if (o.command == "poles") return cli::cmd_poles(o);
    if (o.command == "trim") return cli::cmd_trim(o);
  } catch (const cli::UsageError& e) {  // options that do not fit together (animate)
    std::cerr << "blocksim: " << e.what() << "\n\n" << cli::short_usage(e.command);
    return 2;
  } catch (const engine::DiagramError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "blocksim: " << e.what() << "\n";
    return 1;
  }
  std::cerr << "blocksim: unknown command '" << o.command << "'\n\n" << cli::short_usage("");
  return 2;
}
