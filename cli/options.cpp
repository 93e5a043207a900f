#include "cli/options.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cctype>
#include <cstdlib>
#include <cstring>


namespace cli {
namespace {

using Str = std::string;

double parse_number(const Str& flag, const Str& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    throw UsageError(flag + " expects a number, got '" + text + "'");
  return v;
}

// "500M", "2G", "1024", "1.5k": bytes (K, M, G, T: powers of 1024); >= 0.
double parse_size(const Str& flag, const Str& text) {
  const auto bad = [&] {
    return UsageError(flag + " expects a size such as 500M or 2G, got '" + text + "'");
  };
  Str digits = text;
  double scale = 1;
  if (!digits.empty()) {
    switch (digits.back()) {
      case 'K': case 'k': scale = 1024.0; break;
      case 'M': case 'm': scale = 1024.0 * 1024.0; break;
      case 'G': case 'g': scale = 1024.0 * 1024.0 * 1024.0; break;
      case 'T': case 't': scale = 1024.0 * 1024.0 * 1024.0 * 1024.0; break;
      default: break;
    }
    if (scale != 1) digits.pop_back();
  }
  if (digits.empty() || !(std::isdigit(static_cast<unsigned char>(digits[0])) || digits[0] == '.'))
    throw bad();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(digits.c_str(), &end);
  if (*end != '\0' || errno != 0 || !std::isfinite(v) || v < 0) throw bad();
  return v * scale;
}

void set_run_name(Options& o, const Str&, const Str& n) {
  if (n.empty() || n == "." || n == ".." || n.find('/') != Str::npos)
    throw UsageError("--run-name expects a file name without '/', got '" + n + "'");
  o.run_name = n;
}

void add_include_path(Options& o, const Str& flag, const Str& dir) {
  if (dir.empty()) throw UsageError(flag + " needs a directory");
  o.include_paths.push_back(dir);
}

void set_out(Options& o, const Str&, const Str& v) { o.out = v; }

// --fps, --speed, --trail: a number > 0, kept as the <animation> attribute `name`.
void set_positive(Options& o, const Str& flag, const Str& v, const char* name) {
  if (!(parse_number(flag, v) > 0)) throw UsageError(flag + " expects a number > 0, got '" + v + "'");
  o.anim_overrides.emplace_back(name, v);
}

// --animation-format LIST: a comma-separated subset of mp4, gif, html (each once, in order).
void set_animation_formats(Options& o, const Str& flag, const Str& list) {
  std::vector<Str> formats;
  std::size_t i = 0;
  while (i <= list.size()) {
    const auto comma = std::min(list.find(',', i), list.size());
    const Str f = list.substr(i, comma - i);
    if (f != "mp4" && f != "gif" && f != "html")
      throw UsageError(flag + " expects a comma-separated list of mp4, gif and html (e.g. "
                       "mp4,html), got '" + list + "'");
    if (std::find(formats.begin(), formats.end(), f) == formats.end()) formats.push_back(f);
    i = comma + 1;
  }
  o.animation_formats = formats;
}

std::pair<Str, Str> split_eq(const Str& kv) {
  const auto eq = kv.find('=');
  return {kv.substr(0, eq), eq == Str::npos ? Str() : kv.substr(eq + 1)};
}

// --fix-state ID=V, --fix-input ADDR=V, --fix-output ADDR=V: the target and the value(s).
engine::TrimFix parse_fix(const Str& flag, const Str& kv, const char* what) {
  const auto eq = kv.find('=');
  if (eq == Str::npos || eq == 0 || eq + 1 == kv.size())
    throw UsageError(flag + " expects " + what + "=V, got '" + kv + "'");
  engine::TrimFix f;
  f.target = kv.substr(0, eq);
  f.option = flag + " " + kv;
  try {
    f.values = engine::parse_trim_value(f.option, kv.substr(eq + 1));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return f;
}

// Command groups of the option table.
const std::vector<Str> kLoading{"run", "check", "graph", "params", "draw", "animate", "sweep",
                                "linearize", "bode", "poles", "trim"};  // --set too
const std::vector<Str> kSimulating{"run", "check", "sweep"};  // run settings, --log
const std::vector<Str> kRunSettings{"run", "check", "sweep", "linearize", "bode", "poles", "trim"};
const char* const kAllCommands = "*";

std::vector<CommandSpec> make_commands() {
  return {
      {"run", "FILE", Operands::kOne, "a diagram FILE",
       "simulate; write DIR/<name>.csv and DIR/<name>.json"},
      {"check", "FILE", Operands::kOne, "a diagram FILE",
       "validate; print the flattened blocks and execution order"},
      {"blocks", "[TYPE]", Operands::kOptional, "",
       "block library reference (ports, parameters, equations)"},
      {"graph", "FILE", Operands::kOne, "a diagram FILE", "Graphviz DOT of the flattened diagram"},
      {"params", "FILE", Operands::kOne, "a diagram FILE",
       "settable parameters: path, value, unit, type, feeds"},
      {"rerun", "RUN.json", Operands::kOne, "a run record RUN.json (written by blocksim run)",
       "run a recorded run again; refused if a file changed"},
      {"draw", "FILE", Operands::kOne, "a diagram FILE",
       "SVG picture of the diagram, subsystems nested (Graphviz)"},
      {"plot", "RUN.csv...", Operands::kMany, "one or more RUN.csv files",
       "overlay columns of run CSVs in one figure (.png or .svg)"},
      {"animate", "RUN.csv", Operands::kOne, "a run's RUN.csv (written by blocksim run)",
       "the robot of a run as a video (.mp4, .gif) or an interactive 3-D page (.html)"},
      {"sweep", "FILE", Operands::kOne, "a diagram FILE",
       "run a parameter grid; DIR/sweep.csv lists every run"},
      {"sweep-merge", "DIR...", Operands::kMany, "one or more sweep DIRs",
       "merge the manifests of sweep --shard runs"},
      {"report", "", Operands::kNone, "FILE (use --facts FILE)",
       "run the experiments, check their facts: DIR/index.html"},
      {"linearize", "FILE", Operands::kOne, "a diagram FILE",
       "A, B, C, D around an operating point: DIR/<name>.linear.json"},
      {"bode", "FILE", Operands::kOne, "a diagram FILE",
       "frequency response (DIR/<name>.bode.csv, .png); --loop: margins, closed-loop poles"},
      {"poles", "FILE", Operands::kOne, "a diagram FILE",
       "eigenvalues of A around an operating point, with damping and natural frequency"},
      {"trim", "FILE", Operands::kOne, "a diagram FILE",
       "an operating point (x' = 0, discrete states fixed) with KINSOL: DIR/<name>.op.json"},
  };
}

// Each row names only the fields it sets (designated initializers); the others keep their
// defaults, which GCC's -Wmissing-field-initializers would report row by row.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
std::vector<OptionSpec> make_options() {
  std::vector<OptionSpec> t{
      // ---- what to load -------------------------------------------------------------------
      {.name = "--set", .metavar = "PATH=VALUE", .commands = kLoading,
       .help = "set a parameter or block attribute by its dotted path: a top-level <param> "
               "(mu), a subsystem's <param> (loop.G3), a block attribute (loop.plant.q0); "
               "VALUE is an expression",
       .repeatable = true,
       .apply = [](Options& o, const Str&, const Str& kv) {
         const auto eq = kv.find('=');
         if (eq == Str::npos || eq == 0)
           throw UsageError("--set expects NAME=VALUE, got '" + kv + "'");
         o.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
       }},
      {.name = "--include-path", .metavar = "DIR", .commands = kLoading,
       .help = "let <subsystem file=...> read DIR too (also BLOCKSIM_PATH=DIR1:DIR2); by "
               "default only the diagram's own tree",
       .repeatable = true,
       .apply = add_include_path},
      {.name = "--include-path", .metavar = "DIR", .commands = {"rerun"},
       .help = "search DIR too, after the recorded --include-path directories (e.g. when the "
               "run found a subsystem through BLOCKSIM_PATH)",
       .repeatable = true,
       .apply = add_include_path},
      {.name = "--include-path", .metavar = "DIR", .commands = {"report"},
       .help = "passed on to every run and draw of the report",
       .repeatable = true,
       .apply = add_include_path},
      {.name = "--plugin", .metavar = "FILE", .commands = {"run", "check", "graph", "params", "draw", "animate", "sweep", "blocks", "linearize", "bode", "poles", "trim"},
       .help = "load the block plugin FILE (a shared library built with "
               "blocksim_add_block_library) before the diagram: its block types join the "
               "built-in ones (blocks: their datasheets are listed too)",
       .repeatable = true,
       .apply = [](Options& o, const Str& flag, const Str& file) {
         if (file.empty()) throw UsageError(flag + " needs a plugin file");
         o.plugins.push_back(file);
       }},
      // ---- where results go ---------------------------------------------------------------
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"run"},
       .help = "output directory (default: results)",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"rerun"},
       .help = "output directory instead of the recorded one (relative to the current "
               "directory)",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "FILE", .commands = {"graph"},
       .help = "write the DOT to FILE (default: standard output)",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "FILE", .commands = {"draw"},
       .help = "the SVG file (default: the diagram's stem .svg)",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "FILE", .commands = {"plot"},
       .help = "the figure: FILE.png or FILE.svg",
       .required = "-o FILE.png (or .svg)",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"sweep"},
       .help = "output directory: every run's files and DIR/sweep.csv",
       .required = "--out DIR",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"sweep-merge"},
       .help = "where the merged sweep.csv goes (default: the first DIR)",
       .apply = set_out},
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"report"},
       .help = "output directory (default: results/report); a new or empty folder, or an "
               "earlier report",
       .apply = set_out},
      {.name = "--figures", .metavar = "DIR", .commands = {"run", "rerun"},
       .help = "draw the diagram's <figure>s into DIR/<run name>/ (PNG and SVG); on rerun, "
               "instead of the recorded folder",
       .refusals = {{"sweep", "sweep writes no figures"}},
       .apply = [](Options& o, const Str&, const Str& v) { o.figures = v; }},
      {.name = "--animations", .metavar = "DIR", .commands = {"run", "rerun"},
       .help = "after the run, render the diagram's <animation>s into DIR/<run name>/<id>.mp4 "
               "and .html (see --animation-format); on rerun, instead of the recorded folder",
       .refusals = {{"sweep", "sweep writes no animations"}},
       .apply = [](Options& o, const Str& flag, const Str& v) {
         if (v.empty()) throw UsageError(flag + " needs a directory");
         o.animations = v;
       }},
      {.name = "--animation-format", .metavar = "LIST", .commands = {"run", "rerun"},
       .help = "the files --animations writes of each animation: a comma-separated subset of "
               "mp4, gif and html (default mp4,html); on rerun, instead of the recorded list",
       .apply = set_animation_formats},
      {.name = "--run-name", .metavar = "NAME", .commands = {"run", "linearize", "bode", "poles", "trim"},
       .help = "base name of the result files (default: the file stem, followed by the --set "
               "values when any are given)",
       .refusals = {{"sweep", "sweep names each run from its values"}},
       .apply = set_run_name},
      {.name = "--run-name", .metavar = "NAME", .commands = {"rerun"},
       .help = "base name of the result files (default: the recorded one)",
       .apply = set_run_name},
      {.name = "--format", .metavar = "F", .commands = {"run", "sweep"},
       .help = "csv | mat | both (default csv); .mat is MATLAB v5",
       .apply = [](Options& o, const Str&, const Str& v) {
         if (v != "csv" && v != "mat" && v != "both")
           throw UsageError("--format expects csv, mat or both, got '" + v + "'");
         o.format = v;
       }},
      {.name = "--max-output", .metavar = "SIZE", .commands = {"run", "rerun", "sweep"},
       .help = "cap on a run's estimated output size in bytes, with an optional K, M or G "
               "suffix (powers of 1024), e.g. 500M; 0: no cap",
       .apply = [](Options& o, const Str& flag, const Str& v) {
         o.max_output_bytes = parse_size(flag, v);
       }},
      // ---- what is logged -----------------------------------------------------------------
      {.name = "--log", .metavar = "ADDR[=NAME]", .commands = kSimulating,
       .help = "log one more signal, e.g. --log f.out=force",
       .repeatable = true,
       .apply = [](Options& o, const Str&, const Str& kv) {
         const auto [addr, name] = split_eq(kv);
         o.logs.emplace_back(addr, kv.find('=') == Str::npos ? kv : name);
         if (o.logs.back().second.find_first_of(",\"\r\n") != Str::npos)
           throw UsageError("--log " + kv.substr(0, 200) +
                            ": a CSV column name may not contain ',', '\"', CR or LF");
       }},
      {.name = "--log-state", .metavar = "ID", .commands = kSimulating,
       .help = "log the internal states of block ID, e.g. loop.ctrl.est",
       .repeatable = true,
       .apply = [](Options& o, const Str&, const Str& v) { o.log_states.push_back(v); }},
      // ---- run settings (override the diagram's) --------------------------------------------
      {.name = "--t-end", .metavar = "T", .commands = kRunSettings, .help = "end time [s]",
       .apply = [](Options& o, const Str& f, const Str& v) { o.settings.t_end = parse_number(f, v); }},
      {.name = "--solver", .metavar = "S", .commands = kRunSettings,
       .help = "cvode-bdf | cvode-adams | rk4 | euler",
       .apply = [](Options& o, const Str&, const Str& v) { o.settings.solver = v; }},
      {.name = "--rtol", .metavar = "R", .commands = kRunSettings,
       .help = "relative tolerance (CVODE)",
       .apply = [](Options& o, const Str& f, const Str& v) { o.settings.rtol = parse_number(f, v); }},
      {.name = "--atol", .metavar = "A", .commands = kRunSettings,
       .help = "absolute tolerance (CVODE)",
       .apply = [](Options& o, const Str& f, const Str& v) { o.settings.atol = parse_number(f, v); }},
      {.name = "--max-step", .metavar = "H", .commands = kRunSettings,
       .help = "largest CVODE step [s] (0: unlimited)",
       .apply = [](Options& o, const Str& f, const Str& v) { o.settings.max_step = parse_number(f, v); }},
      {.name = "--step", .metavar = "H", .commands = kRunSettings,
       .help = "fixed step [s] (rk4, euler)",
       .apply = [](Options& o, const Str& f, const Str& v) { o.settings.step = parse_number(f, v); }},
      {.name = "--restart", .metavar = "P", .commands = kRunSettings,
       .help = "CVODE at discontinuities: always | reuse | auto (default auto)",
       .apply = [](Options& o, const Str&, const Str& v) { o.settings.restart = v; }},
      {.name = "--linear-solver", .metavar = "L", .commands = kRunSettings,
       .help = "CVODE's linear solver: auto | dense | klu | band (default auto)",
       .apply = [](Options& o, const Str&, const Str& v) { o.settings.linear_solver = v; }},
      {.name = "--output-step", .metavar = "H", .commands = kRunSettings,
       .help = "logging interval [s]",
       .apply = [](Options& o, const Str& f, const Str& v) { o.settings.output_step = parse_number(f, v); }},
      // ---- linearize ------------------------------------------------------------------------
      {.name = "--input", .metavar = "ADDR", .commands = {"linearize"},
       .help = "an input point: a signal (blk.port) to which the perturbation is added where "
               "it is read; B's and D's columns follow the order given",
       .repeatable = true,
       .required = "at least one --input ADDR",
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         o.lin_inputs.push_back(v);
       }},
      {.name = "--output", .metavar = "ADDR", .commands = {"linearize"},
       .help = "an output point: a signal (blk.port) that is read; C's and D's rows follow "
               "the order given",
       .repeatable = true,
       .required = "at least one --output ADDR",
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         o.lin_outputs.push_back(v);
       }},
      {.name = "--at", .metavar = "T", .commands = {"linearize", "bode", "poles"},
       .help = "the operating point: the simulated state at time T [s] (default 0, the initial "
               "state), or OP.json, an operating point written by blocksim trim (its states, "
               "and its inputs added to their signals)",
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.size() > 5 && v.compare(v.size() - 5, 5, ".json") == 0)
           o.at_op = v;
         else
           o.at = parse_number(f, v);
       }},
      {.name = "--sample-time", .metavar = "H", .commands = {"linearize", "bode", "poles"},
       .help = "the period [s] of the discrete model of a diagram with discrete states or "
               "sample times (default: its smallest period; every discrete block must run at "
               "it); on a continuous diagram, its zero-order-hold discretisation",
       .apply = [](Options& o, const Str& f, const Str& v) {
         o.sample_time = parse_number(f, v);
         if (!(*o.sample_time > 0.0)) throw UsageError(f + " needs a positive number of seconds, not '" + v + "'");
       }},
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"linearize", "bode", "trim"},
       .help = "output directory (default: results)",
       .apply = set_out},
      {.name = "--format", .metavar = "F", .commands = {"linearize"},
       .help = "json | mat | both (default json): DIR/<name>.linear.json, DIR/<name>.linear.mat "
               "(MATLAB v5) or both",
       .apply = [](Options& o, const Str&, const Str& v) {
         if (v != "json" && v != "mat" && v != "both")
           throw UsageError("--format expects json, mat or both, got '" + v + "'");
         o.lin_format = v;
       }},
      // ---- bode, poles ----------------------------------------------------------------------
      {.name = "--input", .metavar = "ADDR", .commands = {"bode"},
       .help = "an input point (blk.port), as for linearize; one column pair of the CSV per "
               "(output, input); with --output, or --loop instead",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         o.lin_inputs.push_back(v);
       }},
      // ---- trim -----------------------------------------------------------------------------
      {.name = "--input", .metavar = "ADDR", .commands = {"trim"},
       .help = "an input point: a signal (blk.port) to which a value u is added where it is "
               "read; u is an unknown unless --fix-input gives it (u = 0: the diagram as it is)",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         o.lin_inputs.push_back(v);
       }},
      {.name = "--output", .metavar = "ADDR", .commands = {"bode"},
       .help = "an output point (blk.port), as for linearize",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         o.lin_outputs.push_back(v);
       }},
      {.name = "--output", .metavar = "ADDR", .commands = {"trim"},
       .help = "a signal (blk.port) whose value at the point is written to the op.json",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         o.lin_outputs.push_back(v);
       }},
      {.name = "--loop", .metavar = "ADDR", .commands = {"bode"},
       .help = "the loop transfer function L opened at the scalar signal ADDR (negative "
               "feedback: L = -return/injection) instead of --input/--output; prints and "
               "writes DIR/<name>.margins.json: gain and phase margins, their frequencies, "
               "the closed-loop poles",
       .apply = [](Options& o, const Str& f, const Str& v) {
         if (v.empty()) throw UsageError(f + " needs a signal address (blk.port)");
         if (o.loop)
           throw UsageError(f + " is given once: the margins are those of one SISO loop (got '" +
                            *o.loop + "' and '" + v + "')");
         o.loop = v;
       }},
      {.name = "--w", .metavar = "A:B:N", .commands = {"bode"},
       .help = "N frequencies log-spaced from 10^A to 10^B rad/s (A < B, N >= 2; default: a "
               "decade below the slowest pole or zero to a decade above the fastest, whole "
               "decades, 400 points; a discrete model up to pi/h)",
       .apply = [](Options& o, const Str& f, const Str& v) {
         const auto c1 = v.find(':');
         const auto c2 = c1 == Str::npos ? Str::npos : v.find(':', c1 + 1);
         if (c2 == Str::npos || v.find(':', c2 + 1) != Str::npos)
           throw UsageError(f + " expects A:B:N (e.g. -2:3:400), got '" + v + "'");
         const double a = parse_number(f + " A", v.substr(0, c1));
         const double b = parse_number(f + " B", v.substr(c1 + 1, c2 - c1 - 1));
         const double n = parse_number(f + " N", v.substr(c2 + 1));
         if (!(a < b))
           throw UsageError(f + " " + v + ": A must be below B (frequencies 10^A to 10^B rad/s)");
         if (n < 2 || n > 1e6 || n != std::floor(n))
           throw UsageError(f + " " + v + ": N must be a whole number of points, 2 to 1000000");
         if (a < -300 || b > 300)
           throw UsageError(f + " " + v + ": A and B must lie in [-300, 300]");
         o.w_grid = Options::WGrid{a, b, static_cast<int>(n)};
       }},
      {.name = "--out", .alias = "-o", .metavar = "DIR", .commands = {"poles"},
       .help = "also write DIR/<name>.poles.json (default: print only)",
       .apply = set_out},
      {.name = "--fix-state", .metavar = "ID=V", .commands = {"trim"},
       .help = "hold block ID's state vector (continuous states, then discrete ones) at V, or "
               "its k-th element with ID[k]=V; V is a number or expression (one for every "
               "element) or a list [a, b]",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) { o.fix_states.push_back(parse_fix(f, v, "ID")); }},
      {.name = "--fix-input", .metavar = "ADDR=V", .commands = {"trim"},
       .help = "give the --input point ADDR the value V instead of solving for it",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) { o.fix_inputs.push_back(parse_fix(f, v, "ADDR")); }},
      {.name = "--fix-output", .metavar = "ADDR=V", .commands = {"trim"},
       .help = "one more equation: the signal ADDR equals V at the point",
       .repeatable = true,
       .apply = [](Options& o, const Str& f, const Str& v) { o.fix_outputs.push_back(parse_fix(f, v, "ADDR")); }},
      {.name = "--tolerance", .metavar = "R", .commands = {"trim"},
       .help = "largest residual accepted, the max-norm of x', of xd+ - xd and of the "
               "--fix-output differences (default 1e-9)",
       .apply = [](Options& o, const Str& f, const Str& v) {
         const double r = parse_number(f, v);
         if (!(r > 0)) throw UsageError(f + " expects a positive number, got '" + v + "'");
         o.trim_tolerance = r;
       }},
      // ---- run from an operating point ------------------------------------------------------
      {.name = "--initial", .metavar = "OP.json", .commands = {"run"},
       .help = "start from the states of an operating point written by blocksim trim (its "
               "inputs are not applied: a run has no input points)",
       .apply = [](Options& o, const Str&, const Str& v) { o.initial = v; }},
      // ---- sweep ----------------------------------------------------------------------------
      {.name = "--vary", .metavar = "PATH=VALUES", .commands = {"sweep"},
       .help = "values as a list V1,V2,... (each an expression) or a range A:STEP:B (B "
               "included); repeated: every combination is run",
       .repeatable = true,
       .required = "at least one --vary PATH=VALUES",
       .apply = [](Options& o, const Str&, const Str& v) { o.varies.push_back(v); }},
      {.name = "--zip", .commands = {"sweep"},
       .help = "pair the --vary lists value by value instead (same lengths)",
       .apply = [](Options& o, const Str&, const Str&) { o.zip = true; }},
      {.name = "--metric", .metavar = "NAME=EXPR", .commands = {"sweep"},
       .help = "a manifest column computed from each run's log, e.g. e_end=final(l1-l1_ref), "
               "peak=max(abs(phidot1)), x4=at(4.0, X)",
       .repeatable = true,
       .apply = [](Options& o, const Str&, const Str& v) { o.metrics.push_back(v); }},
      {.name = "--jobs", .metavar = "N", .commands = {"sweep"},
       .help = "runs at once on N threads (default 1; 0: one per hardware thread)",
       .apply = [](Options& o, const Str& f, const Str& v) {
         const double j = parse_number(f, v);
         if (j < 0 || j != static_cast<int>(j) || j > 4096)
           throw UsageError("--jobs expects a whole number 0..4096 (0: one per hardware "
                            "thread), got '" + v + "'");
         o.jobs = static_cast<int>(j);
       }},
      {.name = "--shard", .metavar = "K/N", .commands = {"sweep"},
       .help = "run only the points with index % N == K-1; writes DIR/sweep.shard-K-of-N.csv "
               "for sweep-merge",
       .apply = [](Options& o, const Str&, const Str& kn) {
         int k = 0, n = 0;
         char extra = 0;
         if (kn.find('/') == Str::npos ||
             std::sscanf(kn.c_str(), "%d/%d%c", &k, &n, &extra) != 2 || n < 1 || k < 1 || k > n)
           throw UsageError("--shard expects K/N with 1 <= K <= N (e.g. 3/8), got '" + kn + "'");
         o.shard = std::make_pair(k, n);
       }},
      // ---- rerun, draw, blocks --------------------------------------------------------------
      {.name = "--force", .commands = {"rerun"},
       .help = "run even if a recorded file changed",
       .apply = [](Options& o, const Str&, const Str&) { o.force = true; }},
      {.name = "--depth", .metavar = "N", .commands = {"draw"},
       .help = "subsystems nested deeper than N are drawn as one box",
       .apply = [](Options& o, const Str& f, const Str& v) {
         const double d = parse_number(f, v);
         if (!(d >= 0 && d <= 1e6) || d != std::floor(d))  // range first: no cast of 1e300
           throw UsageError("--depth expects a whole number >= 0, got '" + v + "'");
         o.depth = static_cast<int>(d);
       }},
      {.name = "--list", .commands = {"blocks"},
       .help = "one line per type: category, type, summary",
       .apply = [](Options& o, const Str&, const Str&) { o.list = true; }},
      // ---- plot -----------------------------------------------------------------------------
      {.name = "--x", .metavar = "COLUMN", .commands = {"plot"},
       .help = "the x axis column (default t)",
       .apply = [](Options& o, const Str&, const Str& v) { o.x = v; }},
      {.name = "--y", .metavar = "COLUMN", .commands = {"plot"},
       .help = "a column to draw, from every CSV",
       .repeatable = true,
       .required = "at least one --y COLUMN",
       .apply = [](Options& o, const Str&, const Str& v) { o.ys.push_back(v); }},
      {.name = "--label", .metavar = "TEXT", .commands = {"plot"},
       .help = "the legend label of each CSV, in order",
       .repeatable = true,
       .apply = [](Options& o, const Str&, const Str& v) { o.labels.push_back(v); }},
      {.name = "--title", .metavar = "TEXT", .commands = {"plot"},
       .help = "the figure's title",
       .apply = [](Options& o, const Str&, const Str& v) { o.title = v; }},
      {.name = "--xlabel", .metavar = "TEXT", .commands = {"plot"},
       .help = "the x axis label",
       .apply = [](Options& o, const Str&, const Str& v) { o.xlabel = v; }},
      {.name = "--ylabel", .metavar = "TEXT", .commands = {"plot"},
       .help = "the y axis label",
       .apply = [](Options& o, const Str&, const Str& v) { o.ylabel = v; }},
      // ---- animate --------------------------------------------------------------------------
      {.name = "--kind", .metavar = "cobot|arm", .commands = {"animate"},
       .help = "cobot: top view of the resizable robot; arm: 3-D view of a DH chain (needs "
               "--from, whose DhChain gives the DH table)",
       .required = "--kind cobot|arm",
       .apply = [](Options& o, const Str& flag, const Str& v) {
         if (v != "cobot" && v != "arm")
           throw UsageError(flag + " expects cobot or arm, got '" + v + "'");
         o.anim_kind = v;
       }},
      {.name = "--out", .alias = "-o", .metavar = "FILE", .commands = {"animate"},
       .help = "the file: FILE.mp4, FILE.gif or FILE.html (three.min.js is copied beside an "
               "HTML page)",
       .required = "-o FILE.mp4 (or .gif, .html)",
       .apply = set_out},
      {.name = "--from", .metavar = "EXPERIMENT.xml", .commands = {"animate"},
       .help = "the diagram the run was made with: its <animation> of --kind is drawn (the "
               "defaults when it declares none), with the DH table of its DhChain for an arm",
       .apply = [](Options& o, const Str& flag, const Str& v) {
         if (v.empty()) throw UsageError(flag + " needs a diagram file");
         o.anim_from = v;
       }},
      {.name = "--id", .metavar = "ID", .commands = {"animate"},
       .help = "the <animation> of --from to draw when it declares several of --kind",
       .apply = [](Options& o, const Str& flag, const Str& v) {
         if (v.empty()) throw UsageError(flag + " needs an animation id");
         o.anim_id = v;
       }},
      {.name = "--fps", .metavar = "N", .commands = {"animate"},
       .help = "frames per second of the video (default: the declared one, else 30)",
       .apply = [](Options& o, const Str& f, const Str& v) { set_positive(o, f, v, "fps"); }},
      {.name = "--speed", .metavar = "FACTOR", .commands = {"animate"},
       .help = "simulated seconds per second of video (default: the declared one, else 1)",
       .apply = [](Options& o, const Str& f, const Str& v) { set_positive(o, f, v, "speed"); }},
      {.name = "--trail", .metavar = "SECONDS", .commands = {"animate"},
       .help = "seconds of path drawn behind the robot (default: the declared one, else all "
               "of it)",
       .apply = [](Options& o, const Str& f, const Str& v) { set_positive(o, f, v, "trail"); }},
      {.name = "--size", .metavar = "WxH", .commands = {"animate"},
       .help = "frame size in pixels, e.g. 640x360 (default: the declared one, else 1280x720)",
       .apply = [](Options& o, const Str& flag, const Str& v) {
         const auto digits = [](const Str& t) {  // a whole number of at most 5 digits, or -1
           if (t.empty() || t.size() > 5) return -1;
           for (char c : t)
             if (!std::isdigit(static_cast<unsigned char>(c))) return -1;
           return std::atoi(t.c_str());
         };
         const auto x = v.find_first_of("xX");
         const int w = x == Str::npos ? -1 : digits(v.substr(0, x));
         const int h = x == Str::npos ? -1 : digits(v.substr(x + 1));
         if (w < 16 || w > 7680 || h < 16 || h > 4320)
           throw UsageError(flag + " expects WxH with 16 <= W <= 7680 and 16 <= H <= 4320 (e.g. "
                            "640x360), got '" + v + "'");
         o.anim_overrides.emplace_back("size", v);
       }},
      {.name = "--column", .metavar = "NAME=VALUE", .commands = {"animate"},
       .help = "give the attribute NAME of the <animation> the value VALUE, a column of the "
               "CSV or a constant, e.g. --column l=l_hat or --column reference=none "
               "(docs/animations.md lists them)",
       .repeatable = true,
       .apply = [](Options& o, const Str& flag, const Str& kv) {
         const auto eq = kv.find('=');
         if (eq == Str::npos || eq == 0 || eq + 1 == kv.size())
           throw UsageError(flag + " expects NAME=VALUE (an attribute of <animation>, e.g. "
                            "l=l_hat), got '" + kv + "'");
         const Str name = kv.substr(0, eq);
         if (name == "id" || name == "kind")
           throw UsageError(flag + " " + kv + ": the animation's " + name + " is given with --" +
                            name);
         o.anim_overrides.emplace_back(name, kv.substr(eq + 1));
       }},
      // ---- report ---------------------------------------------------------------------------
      {.name = "--facts", .metavar = "FILE", .commands = {"report"},
       .help = "a facts file to check (default: those of the report file's documents, with "
               "every experiment of their folders)",
       .repeatable = true,
       .apply = [](Options& o, const Str&, const Str& v) { o.facts.push_back(v); }},
      {.name = "--report-file", .metavar = "FILE", .commands = {"report"},
       .help = "what the report covers: its title, documents, their facts files and experiments "
               "(default: diagrams/report.json)",
       .apply = [](Options& o, const Str&, const Str& v) { o.report_file = v; }},
      {.name = "--jobs", .metavar = "N", .commands = {"report"},
       .help = "experiments run at a time (1..64, default 2)",
       .apply = [](Options& o, const Str& f, const Str& v) {
         const double n = parse_number(f, v);
         if (n < 1 || n > 64 || n != static_cast<int>(n))
           throw UsageError("--jobs expects a whole number in 1..64, got '" + v + "'");
         o.report_jobs = static_cast<int>(n);
       }},
      // ---- every command --------------------------------------------------------------------
      {.name = "--quiet", .alias = "-q",
       .commands = {"run", "rerun", "draw", "plot", "animate", "sweep", "sweep-merge", "report",
                    "linearize", "bode", "poles", "trim"},
       .help = "no progress bar or 'wrote' lines",
       .apply = [](Options& o, const Str&, const Str&) { o.quiet = true; }},
      // Found before the other arguments are parsed (asks_help), wherever it stands.
      {.name = "--help", .alias = "-h", .commands = {kAllCommands},
       .help = "this command's options",
       .apply = [](Options& o, const Str&, const Str&) { o.help_command = o.command; }},
  };
  for (auto& row : t)
    if (row.commands == std::vector<Str>{kAllCommands}) {
      row.commands.clear();
      for (const auto& c : command_table()) row.commands.push_back(c.name);
    }
  return t;
}
#pragma GCC diagnostic pop

bool takes(const OptionSpec& row, const Str& command) {
  return std::find(row.commands.begin(), row.commands.end(), command) != row.commands.end();
}

bool named(const OptionSpec& row, const Str& spelling) {
  return row.name == spelling || (!row.alias.empty() && row.alias == spelling);
}

}  // namespace

const OptionSpec* find_option(const Str& spelling, const Str& command) {
  for (const auto& row : option_table())
    if (named(row, spelling) && takes(row, command)) return &row;
  return nullptr;
}

namespace {

// "a", "a and b", "a, b and c".
Str and_list(const std::vector<Str>& items) {
  Str s;
  for (std::size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "" : i + 1 == items.size() ? " and " : ", ") + items[i];
  return s;
}

// `spelling` names an option, but not one of `command`: where it belongs.
Str elsewhere_message(const Str& spelling, const Str& command) {
  std::vector<Str> cmds;  // in the order of the command table
  for (const auto& c : command_table())
    if (find_option(spelling, c.name)) cmds.push_back(c.name);
  Str reason;
  for (const auto& row : option_table())
    if (named(row, spelling))
      for (const auto& [cmd, why] : row.refusals)
        if (cmd == command) reason = why;
  if (cmds.empty()) return "";
  return spelling + " is an option of " + and_list(cmds) + (reason.empty() ? "" : "; " + reason);
}

Str unknown_option_message(const Str& a, const Str& command) {
  const auto eq = a.find('=');
  if (eq != Str::npos && find_option(a.substr(0, eq), command))
    return "unknown option '" + a + "': give the value after a space (" + a.substr(0, eq) + " " +
           a.substr(eq + 1) + ")";
  std::vector<Str> names;
  for (const auto& row : option_table())
    if (takes(row, command) && std::find(names.begin(), names.end(), row.name) == names.end())
      names.push_back(row.name);
  const auto close = engine::closest_names(a, names, 2, 1);
  return "unknown option '" + a + "'" +
         (close.empty() ? "" : " (" + engine::did_you_mean(close) + ")");
}

// Does `blocksim COMMAND ...` ask for help: --help or -h where an option may stand (not as the
// value of an option)?
bool asks_help(const Str& command, int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    const Str a = argv[i];
    if (a == "--help" || a == "-h") return true;
    const OptionSpec* row = find_option(a, command);
    if (row && !row->metavar.empty()) ++i;  // its value
  }
  return false;
}

// ---- help text --------------------------------------------------------------------------------

constexpr std::size_t kWidth = 79;
constexpr std::size_t kHelpColumn = 24;     // an option's description
constexpr std::size_t kCommandColumn = 22;  // a command's summary

// `text` wrapped to kWidth, the first line after `lead`, the others indented to `column`.
Str wrap(const Str& lead, const Str& text, std::size_t column = kHelpColumn) {
  Str out = lead;
  std::size_t col = lead.size();
  if (col + 2 > column) {  // at least two spaces between a lead and its text, or a new line
    out += "\n";
    col = 0;
  }
  out += Str(column - col, ' ');
  col = column;
  bool first = true;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto sp = text.find(' ', i);
    const Str word = text.substr(i, sp == Str::npos ? Str::npos : sp - i);
    i = sp == Str::npos ? text.size() : sp + 1;
    if (word.empty()) continue;
    if (!first && col + 1 + word.size() > kWidth) {
      out += "\n" + Str(column, ' ');
      col = column;
    } else if (!first) {
      out += " ";
      ++col;
    }
    out += word;
    col += word.size();
    first = false;
  }
  return out + "\n";
}

Str option_lead(const OptionSpec& row) {
  Str s = "  " + (row.alias.empty() ? Str() : row.alias + ", ") + row.name;
  if (!row.metavar.empty()) s += " " + row.metavar;
  return s;
}

Str option_help(const OptionSpec& row) {
  if (row.repeatable && !row.required.empty()) return row.help + " (repeatable; required)";
  if (row.repeatable) return row.help + " (repeatable)";
  if (!row.required.empty()) return row.help + " (required)";
  return row.help;
}

// The options `command` requires, the repeatable ones (what it works on) first: the order of
// the synopsis and of the checks.
std::vector<const OptionSpec*> required_rows(const Str& command) {
  std::vector<const OptionSpec*> out;
  for (const auto& row : option_table())
    if (!row.required.empty() && takes(row, command)) out.push_back(&row);
  std::stable_sort(out.begin(), out.end(), [](const OptionSpec* a, const OptionSpec* b) {
    return a->repeatable && !b->repeatable;
  });
  return out;
}

Str synopsis(const CommandSpec& c) {
  Str s = "blocksim " + c.name;
  if (!c.operands.empty()) s += " " + c.operands;
  for (const OptionSpec* row : required_rows(c.name))
    s += " " + row->name + (row->metavar.empty() ? "" : " " + row->metavar) +
         (row->repeatable ? "..." : "");
  bool optional = false;
  for (const auto& row : option_table())
    optional = optional || (takes(row, c.name) && row.required.empty() && row.name != "--help");
  return s + (optional ? " [options]" : "");
}

Str command_list() {
  Str s = "commands:\n";
  for (const auto& c : command_table())
    s += wrap("  " + c.name + (c.operands.empty() ? "" : " " + c.operands), c.summary,
              kCommandColumn);
  return s;
}

}  // namespace

const std::vector<CommandSpec>& command_table() {
  static const std::vector<CommandSpec> table = make_commands();
  return table;
}

const std::vector<OptionSpec>& option_table() {
  static const std::vector<OptionSpec> table = make_options();
  return table;
}

const CommandSpec* find_command(const std::string& name) {
  for (const auto& c : command_table())
    if (c.name == name) return &c;
  return nullptr;
}

std::string help_text() {
  Str s = "usage: blocksim COMMAND ARGUMENTS [options]\n"
          "       blocksim COMMAND --help    that command's options\n"
          "       blocksim --version | --help\n\n";
  s += command_list();
  s += "\noptions (the commands that take each in brackets):\n";
  for (const auto& row : option_table()) {
    Str cmds;
    for (const auto& c : row.commands) cmds += (cmds.empty() ? "" : ", ") + c;
    if (row.commands.size() == command_table().size()) cmds = "every command";
    s += wrap(option_lead(row), option_help(row) + " [" + cmds + "]");
  }
  s += "\nexit status: 0 success, 1 diagram error (load, compile, settings),\n"
       "2 usage error, 3 simulation failed (partial results written and marked\n"
       "incomplete), 130 interrupted\n";
  return s;
}

std::string command_help(const std::string& command) {
  const CommandSpec* c = find_command(command);
  if (!c) return help_text();
  Str s = "usage: " + synopsis(*c) + "\n" + c->summary + "\n\noptions:\n";
  for (const auto& row : option_table())
    if (takes(row, command)) s += wrap(option_lead(row), option_help(row));
  return s;
}

std::string short_usage(const std::string& command) {
  if (const CommandSpec* c = find_command(command))
    return "usage: " + synopsis(*c) + "\nrun 'blocksim " + command + " --help' for its options\n";
  return "usage: blocksim COMMAND ARGUMENTS [options]\n\n" + command_list() +
         "run 'blocksim --help' for every option\n";
}

bool takes_option(const OptionSpec& row, const std::string& command) {
  return takes(row, command);
}

std::string option_usage(const OptionSpec& row) { return option_lead(row).substr(2); }

std::string option_description(const OptionSpec& row) { return option_help(row); }

std::string command_synopsis(const CommandSpec& command) { return synopsis(command); }

// The paragraph at the end of help_text(), its lines joined: one text for both.
std::string exit_status_text() {
  const Str help = help_text();
  const Str head = "\nexit status: ";
  const auto at = help.rfind(head);
  if (at == Str::npos) return "";
  Str s;
  for (const char ch : help.substr(at + head.size())) s += ch == '\n' ? ' ' : ch;
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

const std::vector<std::string>& help_formats() {
  static const std::vector<Str> formats{"markdown", "man", "bash"};
  return formats;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 0; i < argc; ++i) o.argv.emplace_back(argv[i]);
  if (argc < 2) throw UsageError("no command given");
  const Str cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    o.command = "help";
    if (cmd == "help" && argc > 2 && Str(argv[2]) == "--format") {  // help --format F
      const auto& formats = help_formats();
      if (argc < 4) throw UsageError("--format needs a value");
      if (argc > 4) throw UsageError("unexpected argument '" + Str(argv[4]) + "'");
      o.help_format = argv[3];
      if (std::find(formats.begin(), formats.end(), o.help_format) == formats.end()) {
        Str names;  // "markdown, man or bash"
        for (std::size_t i = 0; i < formats.size(); ++i)
          names += (i == 0 ? "" : i + 1 == formats.size() ? " or " : ", ") + formats[i];
        throw UsageError("help --format expects " + names + ", got '" + o.help_format + "'");
      }
      return o;
    }
    if (cmd == "help" && argc > 2) {
      o.help_command = argv[2];
      if (!find_command(o.help_command))
        throw UsageError("help: unknown command '" + o.help_command + "'");
    }
    return o;
  }
  if (cmd == "--version") {
    o.command = "version";
    return o;
  }
  const CommandSpec* spec = find_command(cmd);
  if (!spec) {
    std::vector<Str> names;
    for (const auto& c : command_table()) names.push_back(c.name);
    const auto close = engine::closest_names(cmd, names, 2, 1);
    throw UsageError("unknown command '" + cmd + "'" +
                     (close.empty() ? "" : " (" + engine::did_you_mean(close) + ")"));
  }
  o.command = cmd;
  try {
    if (asks_help(cmd, argc, argv)) {
      o.command = "help";
      o.help_command = cmd;
      return o;
    }
    std::vector<const OptionSpec*> given;
    for (int i = 2; i < argc; ++i) {
      const Str a = argv[i];
      if (!a.empty() && a[0] == '-') {
        const OptionSpec* row = find_option(a, cmd);
        if (!row) {
          const Str there = elsewhere_message(a, cmd);
          throw UsageError(there.empty() ? unknown_option_message(a, cmd) : there);
        }
        Str value;
        if (!row->metavar.empty()) {
          if (i + 1 >= argc) throw UsageError(a + " needs a value");
          value = argv[++i];
        }
        row->apply(o, a, value);
        given.push_back(row);
        continue;
      }
      switch (spec->kind) {
        case Operands::kMany:
          o.files.push_back(a);
          break;
        case Operands::kNone:
          throw UsageError(cmd + " takes no " + spec->operand_message);
        case Operands::kOne:
        case Operands::kOptional:
          if (!o.file.empty()) throw UsageError("unexpected argument '" + a + "'");
          o.file = a;
          break;
      }
    }
    if (spec->kind == Operands::kOne && o.file.empty())
      throw UsageError(cmd + " needs " + spec->operand_message);
    if (spec->kind == Operands::kMany && o.files.empty())
      throw UsageError(cmd + " needs " + spec->operand_message);
    for (const OptionSpec* row : required_rows(cmd))
      if (std::find(given.begin(), given.end(), row) == given.end())
        throw UsageError(cmd + " needs " + row->required);
  } catch (UsageError& e) {
    e.command = cmd;
    throw;
  }
  return o;
}

}  // namespace cli
