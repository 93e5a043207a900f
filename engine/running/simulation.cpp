#include "engine/running/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <sstream>

#include "engine/model/eval.h"
#include "engine/compiling/jacobian_pattern.h"
#include "engine/infra/text.h"
#include "engine/running/workspace.h"
#include "solvers/cvode_solver.h"
#include "solvers/null_solver.h"
#include <unistd.h>

namespace engine {

// ---- settings ---------------------------------------------------------------------------

RunSettings resolve_settings(const SimSettings& d, const SimSettings& o, const std::string& where) {
  std::vector<Diagnostic> problems;
  // Diagram values are located at the <diagram> element; command-line values at the file with
  // the flag named in the message.
  SourceLoc diagram_loc = d.loc.known() ? d.loc : SourceLoc{where, 0, 0};
  if (diagram_loc.file.empty()) diagram_loc.file = where;
  auto missing = [&](const std::string& attr, const std::string& flag, const std::string& why) {
    Diagnostic dg;
    dg.loc = diagram_loc;
    dg.message = "no " + attr + " given" + why;
    dg.hint = "set " + attr + "=\"...\" on <diagram>, or pass " + flag;
    problems.push_back(dg);
  };
  struct Value {
    std::optional<double> v;
    bool from_cli = false;
  };
  auto pick = [](const std::optional<double>& over, const std::optional<double>& base) {
    return over ? Value{over, true} : Value{base, false};
  };
  // "<what> must be <rule>, got <value> (from <origin>)", located at the diagram or the flag.
  auto bad = [&](const std::string& attr, const std::string& flag, const Value& val,
                 const std::string& rule, const std::string& hint) {
    Diagnostic dg;
    dg.loc = val.from_cli ? SourceLoc{where, 0, 0} : diagram_loc;
    dg.message = attr + " must be " + rule + ", got " + format_double(*val.v) +
                 (val.from_cli ? " (from " + flag + ")" : " (attribute of <diagram>)");
    dg.hint = hint;
    problems.push_back(dg);
  };
  // A positive finite duration or tolerance.
  auto positive = [&](const std::string& attr, const std::string& flag, const Value& val,
                      const std::string& hint = "") {
    if (!(*val.v > 0.0) || !std::isfinite(*val.v))
      bad(attr, flag, val, "finite and > 0", hint);
  };
  RunSettings r;
  r.loc = diagram_loc;
  const Value t_end = pick(o.t_end, d.t_end);
  const Value out = pick(o.output_step, d.output_step);
  const auto solver = o.solver ? o.solver : d.solver;
  const Value rtol = pick(o.rtol, d.rtol);
  const Value atol = pick(o.atol, d.atol);
  const Value max_step = pick(o.max_step, d.max_step);
  const Value step = pick(o.step, d.step);
  if (!t_end.v) missing("t_end", "--t-end", "");
  else positive("t_end", "--t-end", t_end);
  if (!out.v) missing("output_step", "--output-step", "");
  else positive("output_step", "--output-step", out);
  const auto restart = o.restart ? o.restart : d.restart;
  const auto linear_solver = o.linear_solver ? o.linear_solver : d.linear_solver;
  auto one_of = [&](const std::optional<std::string>& v, const std::string& attr,
                    const std::vector<std::string>& names) {
    if (v && std::find(names.begin(), names.end(), *v) == names.end()) {
      Diagnostic dg;
      dg.loc = diagram_loc;
      dg.message = "unknown " + attr + " '" + *v + "' (known: " + text::join(names) + ")";
      problems.push_back(dg);
    }
  };
  one_of(restart, "restart", solvers::restart_policy_names());
  one_of(linear_solver, "linear_solver", solvers::linear_solver_names());
  std::string known;
  for (const auto& n : solvers::solver_names()) known += (known.empty() ? "" : ", ") + n;
  if (!solver) missing("solver", "--solver", " (" + known + ")");
  if (solver) {
    const solvers::SolverInfo* info = solvers::find_solver(*solver);
    if (!info) {
      Diagnostic dg;
      dg.loc = o.solver ? SourceLoc{where, 0, 0} : diagram_loc;
      dg.message = "unknown solver '" + *solver + "'" + (o.solver ? " (from --solver)" : "") +
                   " (known: " + known + ")";
      problems.push_back(dg);
    } else if (info->adaptive()) {
      if (!rtol.v) missing("rtol", "--rtol", " for solver " + *solver);
      else positive("rtol", "--rtol", rtol, "a relative tolerance such as 1e-6");
      if (!atol.v) missing("atol", "--atol", " for solver " + *solver);
      else positive("atol", "--atol", atol, "an absolute tolerance such as 1e-8");
      if (max_step.v && !(*max_step.v >= 0.0 && std::isfinite(*max_step.v)))
        bad("max_step", "--max-step", max_step, "finite and >= 0", "0 means unlimited");
    } else {
      if (!step.v) missing("step", "--step", " for fixed-step solver " + *solver);
      else positive("step", "--step", step);
    }
  }
  if (!problems.empty()) throw DiagramError(problems);
  r.t_end = *t_end.v;
  r.output_step = *out.v;
  r.solver.method = *solver;
  r.solver.rtol = rtol.v.value_or(0.0);
  r.solver.atol = atol.v.value_or(0.0);
  r.solver.max_step = max_step.v.value_or(0.0);
  r.solver.fixed_step = step.v.value_or(0.0);
  // Documented defaults (README, root attributes; measurements under Performance).
  r.solver.restart = restart.value_or("auto");
  r.solver.linear_solver = linear_solver.value_or("auto");
  return r;
}

namespace {

/// Best rational approximation p/q of x with q <= max_den (continued fractions). Every
/// product is checked; a convergent that would overflow ends the expansion.
bool to_rational(double x, long long max_den, long long& p, long long& q) {
  if (!(x > 0.0) || !std::isfinite(x) || x > 1e15) return false;
  long long h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  double v = x;
  for (int i = 0; i < 64; ++i) {
    const double a_d = std::floor(v);
    if (a_d > 1e15) break;
    const long long a = static_cast<long long>(a_d);
    long long h2, k2;
    if (__builtin_mul_overflow(a, h1, &h2) || __builtin_add_overflow(h2, h0, &h2) ||
        __builtin_mul_overflow(a, k1, &k2) || __builtin_add_overflow(k2, k0, &k2))
      break;
    if (k2 > max_den) break;
    h0 = h1;
    h1 = h2;
    k0 = k1;
    k1 = k2;
    if (std::abs(static_cast<double>(h1) / static_cast<double>(k1) - x) <= 1e-12 * x) break;
    const double frac = v - a_d;
    if (frac < 1e-15) break;
    v = 1.0 / frac;
  }
  p = h1;
  q = k1;
  return q > 0 && std::abs(static_cast<double>(p) / static_cast<double>(q) - x) <= 1e-12 * x;
}

/// Largest tick count the engine counts to: tick k's time is (k * num) / den in 64 bits.
constexpr long long kMaxTicks = 4000000000000000000LL;  // 4e18 < 2^63 ~ 9.22e18, with margin

DiagramError grid_error(const SourceLoc& loc, std::string message, std::string hint) {
  Diagnostic dg;
  dg.loc = loc;
  dg.message = std::move(message);
  dg.hint = std::move(hint);
  return DiagramError(dg);
}

}  // namespace

Tick common_tick(const std::vector<double>& durations, const std::string& where) {
  const SourceLoc loc{where, 0, 0};
  const std::string hint =
      "use sample times, output_step and step that are simple multiples of one another "
      "(e.g. 0.001, 0.01, 0.05)";
  long long num = 0, den = 1;  // running gcd as num/den
  double first = 0.0;
  for (double d : durations) {
    if (!(d > 0.0)) continue;
    long long p, q;
    if (!to_rational(d, 1000000000LL, p, q))
      throw grid_error(loc,
                       "time " + format_double(d) +
                           " s is not a ratio of integers with a denominator <= 1e9 (and a "
                           "value <= 1e15 s); sample times, output_step and step must be "
                           "commensurate",
                       hint);
    if (num == 0) {
      num = p;
      den = q;
      first = d;
      continue;
    }
    // gcd(num/den, p/q) = gcd(num * (l/den), p * (l/q)) / l with l = lcm(den, q); every
    // product checked (std::lcm itself would wrap silently).
    const long long g0 = std::gcd(den, q);
    long long l = 0, a = 0, b = 0;
    const bool overflow = __builtin_mul_overflow(den / g0, q, &l) ||
                          __builtin_mul_overflow(num, l / den, &a) ||
                          __builtin_mul_overflow(p, l / q, &b) || l > kMaxTicks ||
                          a > kMaxTicks || b > kMaxTicks;
    if (overflow)
      throw grid_error(loc,
                       "sample times are not commensurate: " + format_double(first) + " s and " +
                           format_double(d) + " s (with the times before) have a common tick "
                           "finer than 64-bit tick counting can represent (1/" +
                           std::to_string(den) + " s and 1/" + std::to_string(q) + " s)",
                       hint);
    num = std::gcd(a, b);
    den = l;
    const long long g = std::gcd(num, den);
    num /= g;
    den /= g;
  }
  if (num == 0) return {1, 1};
  return {num, den};
}

TimeGrid plan_time_grid(const CompiledDiagram& cd, const RunSettings& s) {
  const SourceLoc loc = s.loc.known() ? s.loc : SourceLoc{cd.file.empty() ? cd.name : cd.file, 0, 0};
  TimeGrid g;
  std::vector<double> durations{s.output_step};
  for (const Rate& r : cd.rates) {
    durations.push_back(r.period);
    if (r.offset > 0.0) durations.push_back(r.offset);
  }
  const solvers::SolverInfo* info = solvers::find_solver(s.solver.method);
  if (info && info->fixed_step()) durations.push_back(s.solver.fixed_step);
  try {
    g.tick = common_tick(durations, loc.file);
  } catch (const DiagramError& e) {
    std::vector<Diagnostic> ds = e.diagnostics();
    for (Diagnostic& dg : ds) dg.loc = loc;
    throw DiagramError(ds);
  }
  const double tick_s = static_cast<double>(g.tick.num) / static_cast<double>(g.tick.den);
  // Ticks of a duration (exact for the durations above: each is a multiple of the tick, and
  // common_tick bounded their counts).
  auto ticks_of = [&](double d) {
    return std::llround(d * static_cast<double>(g.tick.den) / static_cast<double>(g.tick.num));
  };
  g.out_ticks = ticks_of(s.output_step);
  long long max_period = g.out_ticks;
  for (const Rate& r : cd.rates) {
    g.rate_period.push_back(ticks_of(r.period));
    g.rate_offset.push_back(ticks_of(r.offset));
    max_period = std::max(max_period, g.rate_period.back());
  }
  // Every tick the run counts is below end + one period (the next hit after t_end); its time
  // is computed as (k * num) / den. All of it must fit in 64 bits.
  const double limit = static_cast<double>(kMaxTicks / g.tick.num - max_period);
  const double end_ticks = std::ceil(s.t_end / tick_s);
  if (!(end_ticks < limit)) {
    const double t_max = limit * tick_s;
    throw grid_error(
        loc,
        "the time grid of this run cannot be represented: t_end = " + format_double(s.t_end) +
            " s is " + format_double(end_ticks) + " ticks of " + format_double(tick_s) +
            " s (the common tick of output_step = " + format_double(s.output_step) +
            " s and the sample times), more than the " + format_double(limit) +
            " that 64-bit tick counting represents; with this grid t_end can be at most " +
            format_double(t_max) + " s",
        "shorten t_end, or use a coarser output_step / sample times");
  }
  g.end_ticks = static_cast<long long>(end_ticks);
  // Output rows: k * out_ticks <= end_ticks, and out_time(k) <= t_end.
  g.out_k_max = g.end_ticks / g.out_ticks;
  while (g.out_k_max > 0 && g.tick.time(g.out_k_max * g.out_ticks) > s.t_end) --g.out_k_max;
  return g;
}

int Log::find(const std::string& name) const {
  for (int i = 0; i < cols(); ++i)
    if (columns[i] == name) return i;
  return -1;
}

Eigen::VectorXd Log::column(const std::string& name) const {
  const int c = find(name);
  if (c < 0) {
    std::string known;
    for (const auto& n : columns) known += (known.empty() ? "" : ", ") + n;
    throw std::out_of_range("no logged column '" + name + "' (columns: " + known + ")");
  }
  Eigen::VectorXd v(rows());
  for (int r = 0; r < rows(); ++r) v[r] = at(r, c);
  return v;
}

// ---- the run ----------------------------------------------------------------------------

struct Simulation::Impl {
  const CompiledDiagram& cd;
  const EvalTables& tab;
  RunSettings settings;
  std::unique_ptr<solvers::Solver> solver;
  solvers::OdeSystem system;

  // Run-time values: the workspace (one per simulation; the model is shared), and the
  // engine's own buffers. All allocated once, before the loop.
  std::unique_ptr<Workspace> ws;
  std::vector<double>& signals;
  std::vector<double>& x;
  std::vector<double>& xd;
  std::vector<double>& mem;
  std::vector<int>& g_fired;
  std::unique_ptr<bool[]>& rate_hit;
  RunState& rs;
  std::vector<double> g, g_pre, xi, held;  ///< g, g_pre: zero-crossing values at a major step
  /// The signals hold the minor outputs at (roots_t, roots_x): set by roots(), cleared by every
  /// other evaluation. A major step at that very point without a hit or event reuses them.
  bool roots_valid = false;
  double roots_t = 0.0;
  std::vector<double> roots_x;

  // Tick bookkeeping.
  Tick tick;
  long long out_ticks = 0, out_k = 0, out_k_max = 0;
  std::vector<long long> rate_period, rate_offset, next_hit;

  // Logging.
  TimeGrid time_grid;
  bool grid_ready = false;
  Log log;
  std::size_t log_width = 0;
  std::vector<double> row;  ///< the row being written (allocated once)
  /// Where each logged column after t comes from: buffer (0 signals, 1 x, 2 xd) and offset.
  std::vector<std::pair<int, int>> log_src;
  RowSink* sink = nullptr;
  bool keep_log = true;
  bool logging = false;  ///< prepared for a run (not for derivatives() alone)

  // Attribution of failures.
  int current_block = -1;
  int nonfinite_block = -1;
  std::string nonfinite_what;
  double nonfinite_t = 0.0;

  RunStats stats;
  std::function<void(double, double)> progress;
  bool prepared = false;

  Impl(const CompiledDiagram& c, RunSettings s)
      : cd(c),
        tab(c.tables),
        settings(std::move(s)),
        ws(c.make_workspace()),
        signals(ws->signals),
        x(ws->x),
        xd(ws->xd),
        mem(ws->mem),
        g_fired(ws->g_fired),
        rate_hit(ws->rate_hit),
        rs(ws->rs) {}

  /// The time grid, validated once (throws DiagramError before anything runs).
  const TimeGrid& grid() {
    if (!grid_ready) {
      time_grid = plan_time_grid(cd, settings);
      grid_ready = true;
    }
    return time_grid;
  }

  std::vector<std::string> columns() const {
    std::vector<std::string> c{"t"};
    for (const LoggedSignal& ls : cd.logs) c.insert(c.end(), ls.columns.begin(), ls.columns.end());
    return c;
  }

  /// Refuse, before the run, a kept log that could not fit in this machine's memory (instead
  /// of a bare std::bad_alloc from the reservation, or later).
  void check_log_memory(long long rows, std::size_t width) const {
    const long long page = sysconf(_SC_PAGESIZE), pages = sysconf(_SC_PHYS_PAGES);
    const double memory = page > 0 && pages > 0 ? static_cast<double>(page) * pages : 0.0;
    const double bytes = static_cast<double>(rows) * static_cast<double>(width) * sizeof(double);
    if ((memory > 0.0 && bytes > memory) ||
        bytes > static_cast<double>(std::numeric_limits<std::ptrdiff_t>::max() / 2)) {
      Diagnostic dg;
      dg.loc = settings.loc;
      if (!dg.loc.known()) dg.loc.file = cd.file.empty() ? cd.name : cd.file;
      dg.message = "the in-memory log of this run would take " + format_double(bytes) +
                   " bytes (" + std::to_string(rows) + " rows x " + std::to_string(width) +
                   " columns x 8 bytes), more than this machine's " + format_double(memory) +
                   " bytes of memory";
      dg.hint =
          "raise output_step or shorten t_end; `blocksim run` streams rows to disk instead";
      throw DiagramError(dg);
    }
  }

  /// Tick grid, buffers and log, before a run (or a standalone derivative evaluation).
  void prepare(bool for_run) {
    const TimeGrid& gr = grid();
    tick = gr.tick;
    out_ticks = gr.out_ticks;
    out_k_max = gr.out_k_max;
    rate_period = gr.rate_period;
    rate_offset = gr.rate_offset;
    next_hit = gr.rate_offset;
    out_k = 0;
    stats = RunStats{};

    // Buffers: the workspace at the model's initial values, and the engine's own.
    ws->reset();
    g.assign(tab.num_g, 0.0);
    g_pre.assign(tab.num_g, 0.0);
    xi.assign(tab.num_x, 0.0);
    held.assign(tab.num_signals, 0.0);
    roots_x.assign(tab.num_x, 0.0);
    roots_valid = false;

    log = Log{};
    log.columns = columns();
    log_width = log.columns.size();
    row.assign(log_width, 0.0);
    log_src.clear();
    for (const LoggedSignal& ls : cd.logs)
      for (int j = 0; j < ls.shape.size(); ++j)
        log_src.emplace_back(ls.buffer == LoggedSignal::Buffer::kSignals  ? 0
                             : ls.buffer == LoggedSignal::Buffer::kStates ? 1
                                                                          : 2,
                             ls.offset + j);
    logging = for_run;
    if (for_run && keep_log) {
      check_log_memory(out_k_max + 1, log_width);
      log.data.reserve(static_cast<std::size_t>(out_k_max + 1) * log_width);
    }

    system.num_states = tab.num_x;
    system.num_roots = tab.num_g;
    system.rhs = [this](double t, const double* xs, double* xdot) { return rhs(t, xs, xdot); };
    system.roots = [this](double t, const double* xs, double* gout) { return roots(t, xs, gout); };
    // Structural Jacobian pattern, when a sparse linear solver may use it.
    system.jac_colptr.clear();
    system.jac_rows.clear();
    const std::string& lin = settings.solver.linear_solver;
    if (lin == "klu" || lin == "band" ||
        (lin == "auto" && tab.num_x >= solvers::CvodeSolver::kSparseCrossover)) {
      // A pattern denser than a quarter of the matrix is not worth it under "auto".
      const std::size_t n = static_cast<std::size_t>(tab.num_x);
      const std::size_t cap = lin == "auto" ? n * n / 4 : n * n;
      jacobian_pattern(cd, system.jac_colptr, system.jac_rows, cap);
    }
    prepared = true;
  }

  /// One output calculation, into its slot of the signal buffer.
  void calc_output(const ExecEntry& e) {
    const BlockLayout& L = tab.blocks[e.block];
    current_block = e.block;
    const int k = L.output_begin + e.output;
    Eval ev(tab, rs, e.block);
    L.block->outputs()[e.output].calc(*L.block, ev,
                                      VectorRef(rs.signals + tab.output_offset[k],
                                                tab.output_shape[k].size()));
  }

  /// The continuous outputs through the execution plan: kernels inline, the rest generic.
  void run_plan(const std::vector<PlanStep>& steps) {
    run_plan_steps(cd.plan, steps, rs.signals, PlanBuffers{rs.signals, rs.x, rs.xd, rs.mem, rs.t},
                   [this](const PlanStep& st) {
                     const PlanGeneric& g = cd.plan.generics[st.c];
                     current_block = g.block_index;
                     (*g.calc)(*g.block, Eval(tab, rs, g.block_index),
                               VectorRef(rs.signals + st.y, st.n));
                   });
  }

  /// The outputs an output row between major steps logs (ExecPlan::rows: the feedthrough
  /// cone of the logged signals). The other signals keep values of another point; nothing
  /// reads them before the next evaluation recomputes them.
  void compute_row_outputs() {
    if (settings.generic_calc || !cd.plan.rows_subset) {
      compute_outputs(false, true);
      return;
    }
    ++rs.pass;
    roots_valid = false;
    ++stats.row_subset_evaluations;
    if (!cd.plan.rows.empty())
      run_plan(cd.plan.rows);
    current_block = -1;
  }

  /// Minor evaluation: the continuous outputs. Major step: also the discrete outputs of the
  /// rates that hit now. Constant outputs are computed once, by compute_constants(). A major
  /// step at which no rate hits computes exactly the minor outputs (cd.order's entries of rate
  /// -1 are minor_order), so it runs the plan too, with rs.major set for the generic steps.
  void compute_outputs(bool major, bool only_minor) {
    ++rs.pass;  // t, x or memory may have changed: every cache is stale
    roots_valid = false;
    if (!only_minor && major) {
      only_minor = true;
      for (std::size_t r = 0; r < cd.rates.size(); ++r) only_minor = only_minor && !rate_hit[r];
    }
    if (only_minor) {
      if (settings.generic_calc) {
        for (const int i : cd.minor_order) calc_output(cd.order[i]);
      } else {
        run_plan(cd.plan.minor);
      }
    } else {
      for (const ExecEntry& e : cd.order) {
        if (e.rate == -2) continue;
        if (e.rate >= 0 && !(major && rate_hit[e.rate])) continue;
        calc_output(e);
      }
    }
    current_block = -1;
  }

  void compute_constants() {
    ++rs.pass;
    for (const ExecEntry& e : cd.order)
      if (e.rate == -2) calc_output(e);
    current_block = -1;
  }

  int rhs(double t, const double* xs, double* xdot) {
    ++stats.rhs_calls;
    rs.t = t;
    rs.x = xs;
    rs.major = false;
    compute_outputs(false, true);
    const auto derivatives = [&](int b) {
      const BlockLayout& L = tab.blocks[b];
      current_block = b;
      Eval ev(tab, rs, b);
      L.block->calc_derivatives(ev, VectorRef(xdot + L.x_begin, L.x_size));
    };
    if (settings.generic_calc) {
      for (int b : cd.state_blocks) derivatives(b);
    } else {
      run_plan_steps(cd.plan, cd.plan.derivatives, xdot,
                     PlanBuffers{rs.signals, rs.x, rs.xd, rs.mem, rs.t},
                     [&](const PlanStep& st) { derivatives(st.a); });
    }
    current_block = -1;
    bool finite = true;  // no early exit: the check runs as one vector loop
    for (int i = 0; i < tab.num_x; ++i) finite &= std::isfinite(xdot[i]);
    return finite ? solvers::kCallbackOk : report_nonfinite(t, xdot);
  }

  /// A non-finite derivative: remember which (for the error message), ask for a retry.
  [[gnu::noinline, gnu::cold]] int report_nonfinite(double t, const double* xdot) {
    for (int i = 0; i < tab.num_x; ++i) {
      if (!std::isfinite(xdot[i])) {
        nonfinite_t = t;
        nonfinite_what = "derivative of state '" + cd.state_names[i] + "' is " +
                         (std::isnan(xdot[i]) ? "NaN" : "infinite");
        nonfinite_block = block_of_state(i);
        break;
      }
    }
    return solvers::kCallbackRecoverable;
  }

  int roots(double t, const double* xs, double* gout) {
    rs.t = t;
    rs.x = xs;
    rs.major = false;
    compute_outputs(false, true);
    roots_valid = true;
    roots_t = t;
    std::copy(xs, xs + tab.num_x, roots_x.begin());
    eval_zero_crossings(gout);
    return solvers::kCallbackOk;
  }

  int block_of_state(int i) const {
    for (int b : cd.state_blocks) {
      const BlockLayout& L = tab.blocks[b];
      if (i >= L.x_begin && i < L.x_begin + L.x_size) return b;
    }
    return -1;
  }

  void write_row(double t) {
    if (!logging) return;  // a standalone derivative evaluation logs nothing
    const double* const from[3] = {rs.signals, rs.x, rs.xd};
    double* r = row.data();
    *r++ = t;
    for (const auto& [buffer, offset] : log_src) *r++ = from[buffer][offset];
    if (keep_log) {
      ENGINE_DEMAND(log.data.size() + log_width <= log.data.capacity());
      log.data.insert(log.data.end(), row.begin(), row.end());
    } else {
      ++log.rows_not_kept;
    }
    ++stats.output_rows;
    if (sink) sink->write_row(row);
  }

  double out_time(long long k) const { return tick.time(k * out_ticks); }

  /// The zero-crossing functions at the signals as they are now, into `out` (num_g values).
  void eval_zero_crossings(double* out) {
    for (int b : cd.zc_blocks) {
      const BlockLayout& L = tab.blocks[b];
      current_block = b;
      Eval ev(tab, rs, b);
      L.block->calc_zero_crossings(ev, VectorRef(out + L.g_begin, L.g_size));
    }
    current_block = -1;
  }

  /// A located crossing (g_fired) says on which side of zero its function ended the solver's
  /// step. When this major step moved the function (a held output of a hit, or memory that an
  /// earlier update pass changed) back strictly to the side it came from, the crossing is
  /// undone: it is cleared, and the block decides from its inputs as they are now, as at a
  /// major step without an event. A function this step did not change keeps its crossing, so a
  /// value a rounding error short of zero at a located root still counts as crossed.
  void drop_undone_crossings() {
    eval_zero_crossings(g.data());
    for (int i = 0; i < tab.num_g; ++i) {
      if (g_fired[i] == 0 || g[i] == g_pre[i]) continue;
      if ((g_fired[i] > 0 && g[i] < 0.0) || (g_fired[i] < 0 && g[i] > 0.0)) g_fired[i] = 0;
    }
  }

  /// Steps 1-4 of a major step at rs.t with x. Returns true if the solver must restart; `hard`
  /// (if given) is set when a state was reset or memory changed, i.e. more than a held discrete
  /// output changed.
  bool major_step(bool any_hit, bool* hard = nullptr) {
    ++stats.major_steps;
    rs.major = true;
    rs.x = x.data();
    // Held discrete outputs before the hit, to see whether they change.
    std::size_t h = 0;
    if (any_hit) {
      for (const ExecEntry& e : cd.order) {
        if (e.rate < 0 || !rate_hit[e.rate]) continue;
        const int k = tab.blocks[e.block].output_begin + e.output;
        for (int j = 0; j < tab.output_shape[k].size(); ++j)
          held[h++] = rs.signals[tab.output_offset[k] + j];
      }
    }
    // CVODE evaluated the zero-crossing functions at the end of the step it has just taken:
    // when nothing hit or fired, the signals already hold this point's outputs (same t, same
    // state bit for bit, memory unchanged since; no output reads whether the step is major).
    const auto reuse = [&] {
      return settings.reuse_root_outputs && !any_hit && roots_valid && roots_t == rs.t &&
             std::all_of(g_fired.begin(), g_fired.end(), [](int f) { return f == 0; }) &&
             std::equal(roots_x.begin(), roots_x.end(), x.begin(),
                        [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; });
    };
    // The outputs at this point are read by major-step blocks, the held outputs of a hit, an
    // event's blocks, an output row at this time and the final values (the last step); a
    // major step with none of them (a continuous diagram between output times) leaves them
    // to the next evaluation, which computes every output it reads.
    const bool row_now = out_k <= out_k_max && out_time(out_k) == rs.t;
    const bool fired = std::any_of(g_fired.begin(), g_fired.end(), [](int f) { return f != 0; });
    const bool needed = any_hit || row_now || !cd.major_blocks.empty() || rs.t >= settings.t_end ||
                        fired;
    if (fired) {
      // The zero-crossing functions as the solver saw them when it located the crossing:
      // the outputs at (t, x) before this step's hits and memory updates. Without a hit they
      // are also this major step's first outputs.
      compute_outputs(false, true);
      eval_zero_crossings(g_pre.data());
      if (any_hit) {
        compute_outputs(true, false);
        drop_undone_crossings();
      }
    } else if (!needed) {
      ++stats.major_outputs_skipped;
      roots_valid = false;
    } else if (reuse()) {
      ++stats.major_outputs_reused;
    } else {
      compute_outputs(true, false);
    }
    bool restart = false;
    for (int iter = 0;; ++iter) {
      if (fired && iter > 0) drop_undone_crossings();  // memory changed in the pass before
      bool changed = false;
      for (int b : cd.major_blocks) {
        current_block = b;
        Eval ev(tab, rs, b);
        MajorStep m(tab, rs, x.data(), b);
        changed = tab.blocks[b].block->update_major(ev, m) || changed;
        restart = restart || m.state_reset();
        if (hard && m.state_reset()) *hard = true;
      }
      current_block = -1;
      if (!changed) break;
      restart = true;
      if (hard) *hard = true;
      if (iter > 50) {
        SimulationError::Info info;
        info.diagram = cd.file.empty() ? cd.name : cd.file;
        info.t = rs.t;
        info.detail = "block memory does not settle at a major step (chattering event?)";
        throw SimulationError(info);
      }
      compute_outputs(true, false);
    }
    if (any_hit) {
      std::size_t h2 = 0;
      for (const ExecEntry& e : cd.order) {
        if (e.rate < 0 || !rate_hit[e.rate]) continue;
        const int k = tab.blocks[e.block].output_begin + e.output;
        for (int j = 0; j < tab.output_shape[k].size(); ++j)
          if (held[h2++] != rs.signals[tab.output_offset[k] + j]) restart = true;
      }
    }
    // Log at this time if it is an output time (after the hit outputs).
    if (row_now) {  // out_k and rs.t are unchanged since
      write_row(rs.t);
      ++out_k;
    }
    if (any_hit) {
      for (std::size_t r = 0; r < cd.rates.size(); ++r) {
        if (!rate_hit[r]) continue;
        ++stats.discrete_hits;
        for (int b : cd.discrete_blocks[r]) {
          const BlockLayout& L = tab.blocks[b];
          if (L.xd_size == 0) continue;
          current_block = b;
          Eval ev(tab, rs, b);
          L.block->update_discrete(ev, VectorRef(xd.data() + L.xd_begin, L.xd_size));
        }
      }
      current_block = -1;
    }
    rs.major = false;
    return restart;
  }

  SimulationError make_error(const std::string& flag, int flag_value, double t,
                             const std::string& detail) {
    SimulationError::Info info;
    info.diagram = cd.file.empty() ? cd.name : cd.file;
    info.t = t;
    info.flag_name = flag;
    info.flag = flag_value;
    info.detail = detail;
    int blame = -1;
    if (nonfinite_block >= 0) {
      blame = nonfinite_block;
      info.detail = nonfinite_what + (detail.empty() ? "" : "; " + detail);
    } else if (current_block >= 0) {
      blame = current_block;
    } else {
      // Look for a non-finite signal, then for the state with the largest weighted error.
      for (int b = 0; b < cd.num_blocks() && blame < 0; ++b) {
        const BlockLayout& L = tab.blocks[b];
        for (std::size_t o = 0; o < L.block->outputs().size() && blame < 0; ++o) {
          const int k = L.output_begin + static_cast<int>(o);
          for (int j = 0; j < tab.output_shape[k].size(); ++j) {
            const double v = rs.signals[tab.output_offset[k] + j];
            if (!std::isfinite(v)) {
              blame = b;
              info.signal = "output '" + L.block->outputs()[o].name + "'";
              info.detail = std::string("is ") + (std::isnan(v) ? "NaN" : "infinite") +
                            (detail.empty() ? "" : "; " + detail);
              break;
            }
          }
        }
      }
      if (blame < 0 && solver && tab.num_x > 0) {
        std::vector<double> err(tab.num_x);
        solver->local_error_weights(err);
        const auto it = std::max_element(err.begin(), err.end());
        if (*it > 0.0) {
          const int i = static_cast<int>(it - err.begin());
          blame = block_of_state(i);
          info.signal = "state '" + cd.state_names[i] + "'";
          std::ostringstream os;
          os << "has the largest weighted local error (" << *it << ")";
          info.detail = os.str() + (detail.empty() ? "" : "; " + detail);
        }
      }
    }
    if (blame >= 0) {
      info.block = tab.blocks[blame].id;
      info.block_type = tab.blocks[blame].block->type();
    }
    return SimulationError(info);
  }
};

Simulation::Simulation(std::shared_ptr<const CompiledDiagram> diagram, RunSettings settings)
    : cd_(std::move(diagram)) {
  ENGINE_DEMAND(cd_ != nullptr);
  impl_ = std::make_unique<Impl>(*cd_, std::move(settings));
}

Simulation::~Simulation() = default;

void Simulation::set_progress(std::function<void(double, double)> callback) {
  impl_->progress = std::move(callback);
}

RunResult Simulation::run() {
  Impl& m = *impl_;
  const CompiledDiagram& cd = *cd_;
  const EvalTables& tab = cd.tables;
  const std::string where = cd.file.empty() ? cd.name : cd.file;
  const auto wall0 = std::chrono::steady_clock::now();

  RunResult result;
  result.settings = m.settings;

  m.prepare(true);

  double t = 0.0;
  auto fail = [&](const SimulationError& e) {
    result.completed = false;
    result.error = e;
    result.t_reached = t;
  };
  auto finish = [&]() {
    if (m.solver) {
      result.stats.solver = m.solver->stats();
      result.integrator = m.solver->name();
    }
    m.stats.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const solvers::SolverStats ss = result.stats.solver;
    result.stats = m.stats;
    result.stats.solver = ss;
    result.log = std::move(m.log);
    return std::move(result);
  };

  bool rows_at_major_steps = false;
  try {
    // Without continuous states there is nothing to integrate (and CVODE needs one state);
    // the steps are still as long as the chosen solver's: max_step under CVODE, the fixed
    // step under rk4 and euler.
    if (tab.num_x == 0) {
      const solvers::SolverInfo* info = solvers::find_solver(m.settings.solver.method);
      m.solver = std::make_unique<solvers::NullSolver>(
          info && info->fixed_step() ? m.settings.solver.fixed_step : m.settings.solver.max_step,
          m.settings.solver.max_num_steps);
    } else {
      m.solver = solvers::make_solver(m.settings.solver);
    }
    // Output rows at major steps (the stepping contract, docs/stepping.md). The stateless
    // path stops at every output time. rk4 and euler report a zero crossing only at the end
    // of the step that contains it, so inside that step the block's mode is the one before
    // the crossing: with zero-crossing functions in the diagram they stop at every output
    // time too. Otherwise a row inside a step comes from the dense output, as under CVODE,
    // whose located crossings end its steps (no mode changes inside one); memory without a
    // zero crossing is bookkeeping that holds inside a step (Unwrap, Derivative).
    rows_at_major_steps = tab.num_x == 0 || (!m.solver->adaptive() && tab.num_g > 0);
  } catch (const std::invalid_argument& e) {
    Diagnostic dg;
    dg.loc.file = where;
    dg.message = e.what();
    throw DiagramError(dg);
  }

  try {
    // t0: constants, the first major step (all rates with zero offset hit), solver start.
    m.rs.t = 0.0;
    m.compute_constants();
    bool any_hit = false;
    for (std::size_t r = 0; r < cd.rates.size(); ++r) {
      m.rate_hit[r] = m.next_hit[r] == 0;
      any_hit = any_hit || m.rate_hit[r];
    }
    m.major_step(any_hit);
    for (std::size_t r = 0; r < cd.rates.size(); ++r) {
      if (m.rate_hit[r]) m.next_hit[r] += m.rate_period[r];
      m.rate_hit[r] = false;
    }
    m.solver->initialize(m.system, 0.0, m.x);

    const double t_end = m.settings.t_end;
    long step_count = 0;
    auto last_progress = std::chrono::steady_clock::now();
    while (t < t_end) {
      if (stop_flag_ && stop_flag_->load(std::memory_order_relaxed)) {
        result.interrupted = true;
        SimulationError::Info info;
        info.diagram = where;
        info.t = t;
        info.detail = "interrupted";
        fail(SimulationError(info));
        return finish();
      }
      long long hit_tick = -1;
      for (long long nh : m.next_hit)
        if (hit_tick < 0 || nh < hit_tick) hit_tick = nh;
      double t_stop = t_end;
      if (hit_tick >= 0 && m.tick.time(hit_tick) < t_end) t_stop = m.tick.time(hit_tick);
      if (rows_at_major_steps && m.out_k <= m.out_k_max) {
        const double to = m.out_time(m.out_k);
        if (to > t && to < t_stop) t_stop = to;
      }

      solvers::StepResult sr;
      if (t_stop > t) {
        sr = m.solver->step(t_stop);
      } else {  // a hit exactly at the current time (reached through an event): no step
        sr.t = t;
        sr.reached_stop = true;
      }
      m.nonfinite_block = -1;  // the step succeeded: earlier retries are forgiven
      // Dense output for output times strictly inside the step.
      while (m.out_k <= m.out_k_max) {
        const double to = m.out_time(m.out_k);
        if (!(to < sr.t))
          break;
        m.solver->interpolate(to, m.xi);
        m.rs.t = to;
        m.rs.x = m.xi.data();
        m.compute_row_outputs();
        m.write_row(to);
        ++m.out_k;
      }
      t = sr.t;
      const auto xs = m.solver->state();
      std::copy(xs.begin(), xs.end(), m.x.begin());
      m.rs.t = t;
      // Which rates hit, which zero crossings fired.
      any_hit = false;
      if (sr.reached_stop && hit_tick >= 0 && t == m.tick.time(hit_tick)) {
        for (std::size_t r = 0; r < cd.rates.size(); ++r) {
          m.rate_hit[r] = m.next_hit[r] == hit_tick;
          any_hit = any_hit || m.rate_hit[r];
        }
      }
      if (sr.root_found) {
        const auto fired = m.solver->roots_fired();
        std::copy(fired.begin(), fired.end(), m.g_fired.begin());
        ++m.stats.zero_crossing_events;
      }
      bool hard = sr.root_found;
      const bool restart = m.major_step(any_hit, &hard) || sr.root_found;
      if (sr.root_found) std::fill(m.g_fired.begin(), m.g_fired.end(), 0);
      for (std::size_t r = 0; r < cd.rates.size(); ++r) {
        if (m.rate_hit[r]) m.next_hit[r] += m.rate_period[r];
        m.rate_hit[r] = false;
      }
      // Only held discrete outputs changed: the solver may continue (restart policy "auto").
      if (restart && t < t_end) {
        if (hard)
          m.solver->reinitialize(t, m.x);
        else
          m.solver->input_changed(t, m.x);
      }

      if (m.progress && (++step_count & 63) == 0) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last_progress > std::chrono::milliseconds(100)) {
          m.progress(t, t_end);
          last_progress = now;
        }
      }
    }
    result.completed = true;
    result.t_reached = t;
    if (m.progress) m.progress(t, t_end);
  } catch (const solvers::SolverError& e) {
    fail(m.make_error(e.flag_name(), e.flag(), e.t(), ""));
  } catch (const SimulationError& e) {
    fail(e);
  } catch (const OutputWriteError& e) {  // the sink, not a block: blame nobody
    SimulationError::Info info;
    info.diagram = where;
    info.t = m.rs.t;
    info.detail = e.what();
    fail(SimulationError(info));
  } catch (const std::exception& e) {
    fail(m.make_error("", 0, m.rs.t, e.what()));
  }
  return finish();
}

void Simulation::derivatives(double t, std::span<const double> x, std::span<double> xdot) {
  Impl& m = *impl_;
  ENGINE_DEMAND(static_cast<int>(x.size()) == cd_->tables.num_x);
  ENGINE_DEMAND(static_cast<int>(xdot.size()) == cd_->tables.num_x);
  if (!m.prepared) {
    m.prepare(false);
    m.rs.t = 0.0;
    m.compute_constants();
    m.major_step(false);
  }
  int rc = solvers::kCallbackOk;
  m.nonfinite_block = -1;
  try {
    rc = m.rhs(t, x.data(), xdot.data());
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {  // a block failed: name it (current_block)
    const SimulationError err = m.make_error("", 0, t, e.what());
    m.current_block = -1;
    throw err;
  }
  if (rc != solvers::kCallbackOk) {  // a non-finite derivative: name its block and state
    const SimulationError err = m.make_error("", 0, t, "");
    m.nonfinite_block = -1;
    throw err;
  }
}

void Simulation::set_row_sink(RowSink* sink) { impl_->sink = sink; }
void Simulation::set_keep_log(bool keep) { impl_->keep_log = keep; }
const TimeGrid& Simulation::time_grid() { return impl_->grid(); }
std::vector<std::string> Simulation::columns() const { return impl_->columns(); }

Eigen::VectorXd Simulation::final_state() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->x.data(),
                                           static_cast<Eigen::Index>(impl_->x.size()));
}

Eigen::VectorXd Simulation::final_value(const std::string& address) const {
  const auto [b, k] = cd_->find_output(address);
  const int idx = cd_->tables.blocks[b].output_begin + k;
  const int off = cd_->tables.output_offset[idx];
  return Eigen::Map<const Eigen::VectorXd>(impl_->signals.data() + off,
                                           cd_->tables.output_shape[idx].size());
}

}  // namespace engine
