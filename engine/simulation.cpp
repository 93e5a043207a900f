#include "engine/simulation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "engine/eval.h"
#include "engine/workspace.h"
#include "engine/jacobian_pattern.h"
#include "solvers/cvode_solver.h"
#include "solvers/null_solver.h"

namespace engine {

// ---- settings ---------------------------------------------------------------------------

RunSettings resolve_settings(const SimSettings& d, const SimSettings& o, const std::string& where) {
  std::vector<Diagnostic> problems;
  auto missing = [&](const std::string& attr, const std::string& flag, const std::string& why) {
    Diagnostic dg;
    dg.loc.file = where;
    dg.message = "no " + attr + " given" + why;
    dg.hint = "set " + attr + "=\"...\" on <diagram>, or pass " + flag;
    problems.push_back(dg);
  };
  auto bad = [&](const std::string& msg) {
    Diagnostic dg;
    dg.loc.file = where;
    dg.message = msg;
    problems.push_back(dg);
  };
  auto pick = [](const auto& over, const auto& base) { return over ? over : base; };
  RunSettings r;
  const auto t_end = pick(o.t_end, d.t_end);
  const auto out = pick(o.output_step, d.output_step);
  const auto solver = pick(o.solver, d.solver);
  const auto rtol = pick(o.rtol, d.rtol);
  const auto atol = pick(o.atol, d.atol);
  const auto max_step = pick(o.max_step, d.max_step);
  const auto step = pick(o.step, d.step);
  const auto restart = pick(o.restart, d.restart);
  const auto linear_solver = pick(o.linear_solver, d.linear_solver);
  auto one_of = [&](const std::optional<std::string>& v, const std::string& attr,
                    const std::vector<std::string>& names) {
    if (v && std::find(names.begin(), names.end(), *v) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      bad("unknown " + attr + " '" + *v + "' (known: " + known + ")");
    }
  };
  one_of(restart, "restart", solvers::restart_policy_names());
  one_of(linear_solver, "linear_solver", solvers::linear_solver_names());
  if (!t_end) missing("t_end", "--t-end", "");
  else if (!(*t_end > 0.0) || !std::isfinite(*t_end)) bad("t_end must be > 0, got " + std::to_string(*t_end));
  if (!out) missing("output_step", "--output-step", "");
  else if (!(*out > 0.0)) bad("output_step must be > 0, got " + std::to_string(*out));
  if (!solver) missing("solver", "--solver", " (cvode-bdf, cvode-adams, rk4 or euler)");
  if (solver) {
    const auto names = solvers::solver_names();
    if (std::find(names.begin(), names.end(), *solver) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      bad("unknown solver '" + *solver + "' (known: " + known + ")");
    } else if (solver->rfind("cvode", 0) == 0) {
      if (!rtol) missing("rtol", "--rtol", " for solver " + *solver);
      else if (!(*rtol > 0.0)) bad("rtol must be > 0");
      if (!atol) missing("atol", "--atol", " for solver " + *solver);
      else if (!(*atol > 0.0)) bad("atol must be > 0");
      if (max_step && !(*max_step >= 0.0)) bad("max_step must be >= 0 (0: unlimited)");
    } else {
      if (!step) missing("step", "--step", " for fixed-step solver " + *solver);
      else if (!(*step > 0.0)) bad("step must be > 0");
    }
  }
  if (!problems.empty()) throw DiagramError(problems);
  r.t_end = *t_end;
  r.output_step = *out;
  r.solver.method = *solver;
  r.solver.rtol = rtol.value_or(0.0);
  r.solver.atol = atol.value_or(0.0);
  r.solver.max_step = max_step.value_or(0.0);
  r.solver.fixed_step = step.value_or(0.0);
  // Documented defaults (README, root attributes; measurements under Performance).
  r.solver.restart = restart.value_or("reuse");
  r.solver.linear_solver = linear_solver.value_or("auto");
  return r;
}

namespace {

/// Best rational approximation p/q of x with q <= max_den (continued fractions).
bool to_rational(double x, long long max_den, long long& p, long long& q) {
  long long h0 = 0, h1 = 1, k0 = 1, k1 = 0;
  double v = x;
  for (int i = 0; i < 64; ++i) {
    const double a_d = std::floor(v);
    if (a_d > 1e15) break;
    const long long a = static_cast<long long>(a_d);
    const long long h2 = a * h1 + h0, k2 = a * k1 + k0;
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

}  // namespace

Tick common_tick(const std::vector<double>& durations, const std::string& where) {
  long long num = 0, den = 1;  // running gcd as num/den
  for (double d : durations) {
    if (!(d > 0.0)) continue;
    long long p, q;
    if (!to_rational(d, 1000000000LL, p, q)) {
      Diagnostic dg;
      dg.loc.file = where;
      dg.message = "time " + std::to_string(d) + " s is not a ratio of integers with a "
                   "denominator <= 1e9; sample times, output_step and step must be commensurate";
      throw DiagramError(dg);
    }
    if (num == 0) {
      num = p;
      den = q;
      continue;
    }
    // gcd(num/den, p/q) = gcd(num*q', p*den') / lcm(den, q)
    const long long l = std::lcm(den, q);
    if (l > 4000000000000000000LL / std::max<long long>(1, std::max(num, p))) {
      Diagnostic dg;
      dg.loc.file = where;
      dg.message = "sample times are not commensurate: their common tick would be too fine";
      throw DiagramError(dg);
    }
    num = std::gcd(num * (l / den), p * (l / q));
    den = l;
    const long long g = std::gcd(num, den);
    num /= g;
    den /= g;
  }
  if (num == 0) return {1, 1};
  return {num, den};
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
  std::vector<double> g, xi, held;

  // Tick bookkeeping.
  Tick tick;
  long long out_ticks = 0, out_k = 0, out_k_max = 0;
  std::vector<long long> rate_period, rate_offset, next_hit;

  // Logging.
  Log log;
  std::size_t log_width = 0;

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

  /// Tick grid, buffers and log, before a run (or a standalone derivative evaluation).
  void prepare(const std::string& where) {
    // Tick grid: rates, output step, fixed step.
    std::vector<double> durations{settings.output_step};
    for (const Rate& r : cd.rates) {
      durations.push_back(r.period);
      if (r.offset > 0.0) durations.push_back(r.offset);
    }
    const bool fixed = settings.solver.method == "rk4" || settings.solver.method == "euler";
    if (fixed) durations.push_back(settings.solver.fixed_step);
    tick = common_tick(durations, where);
    auto ticks_of = [&](double d) {
      return std::llround(d * static_cast<double>(tick.den) / static_cast<double>(tick.num));
    };
    out_ticks = ticks_of(settings.output_step);
    out_k_max = static_cast<long long>(
        std::floor(settings.t_end / settings.output_step * (1.0 + 1e-12)));
    while (out_k_max > 0 && out_time(out_k_max) > settings.t_end) --out_k_max;
    rate_period.clear();
    rate_offset.clear();
    next_hit.clear();
    out_k = 0;
    stats = RunStats{};
    for (const Rate& r : cd.rates) {
      rate_period.push_back(ticks_of(r.period));
      rate_offset.push_back(ticks_of(r.offset));
      next_hit.push_back(ticks_of(r.offset));
    }

    // Buffers: the workspace at the model's initial values, and the engine's own.
    ws->reset();
    g.assign(tab.num_g, 0.0);
    xi.assign(tab.num_x, 0.0);
    held.assign(tab.num_signals, 0.0);

    log.columns = {"t"};
    for (const LoggedSignal& ls : cd.logs)
      log.columns.insert(log.columns.end(), ls.columns.begin(), ls.columns.end());
    log_width = log.columns.size();
    log.data.clear();
    log.data.reserve(static_cast<std::size_t>(out_k_max + 1) * log_width);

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
  void run_plan() {
    const ExecPlan& plan = cd.plan;
    KernelArgs a;
    a.signals = rs.signals;
    for (const PlanStep& s : plan.minor) {
      if (s.kernel.op == KernelOp::kNone) {
        calc_output(cd.order[s.entry]);
        continue;
      }
      a.in_offset = plan.in_offset.data() + s.in_begin;
      a.in_size = plan.in_size.data() + s.in_begin;
      a.nin = s.nin;
      a.x = rs.x + s.x;
      a.xd = rs.xd + s.xd;
      a.mem = rs.mem + s.mem;
      a.y = rs.signals + s.y;
      a.ny = s.ny;
      run_kernel(s.kernel, a);
    }
  }

  /// Minor evaluation: the continuous outputs. Major step: also the discrete outputs of the
  /// rates that hit now. Constant outputs are computed once, by compute_constants().
  void compute_outputs(bool major, bool only_minor) {
    ++rs.pass;  // t, x or memory may have changed: every cache is stale
    if (only_minor) {
      if (settings.generic_calc) {
        for (const int i : cd.minor_order) calc_output(cd.order[i]);
      } else {
        run_plan();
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
    for (int b : cd.state_blocks) {
      const BlockLayout& L = tab.blocks[b];
      current_block = b;
      Eval ev(tab, rs, b);
      L.block->calc_derivatives(ev, VectorRef(xdot + L.x_begin, L.x_size));
    }
    current_block = -1;
    for (int i = 0; i < tab.num_x; ++i) {
      if (!std::isfinite(xdot[i])) {
        nonfinite_t = t;
        nonfinite_what = "derivative of state '" + cd.state_names[i] + "' is " +
                         (std::isnan(xdot[i]) ? "NaN" : "infinite");
        nonfinite_block = block_of_state(i);
        return solvers::kCallbackRecoverable;
      }
    }
    return solvers::kCallbackOk;
  }

  int roots(double t, const double* xs, double* gout) {
    rs.t = t;
    rs.x = xs;
    rs.major = false;
    compute_outputs(false, true);
    for (int b : cd.zc_blocks) {
      const BlockLayout& L = tab.blocks[b];
      current_block = b;
      Eval ev(tab, rs, b);
      L.block->calc_zero_crossings(ev, VectorRef(gout + L.g_begin, L.g_size));
    }
    current_block = -1;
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
    ENGINE_DEMAND(log.data.size() + log_width <= log.data.capacity());
    log.data.push_back(t);
    for (const LoggedSignal& ls : cd.logs) {
      const double* from = ls.buffer == LoggedSignal::Buffer::kSignals ? rs.signals
                           : ls.buffer == LoggedSignal::Buffer::kStates ? rs.x
                                                                         : rs.xd;
      for (int j = 0; j < ls.shape.size(); ++j) log.data.push_back(from[ls.offset + j]);
    }
    ++stats.output_rows;
  }

  double out_time(long long k) const { return tick.time(k * out_ticks); }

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
    compute_outputs(true, false);
    bool restart = false;
    for (int iter = 0;; ++iter) {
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
    if (out_k <= out_k_max && out_time(out_k) == rs.t) {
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

  m.prepare(where);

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

  try {
    // Without continuous states there is nothing to integrate (and CVODE needs one state).
    if (tab.num_x == 0)
      m.solver = std::make_unique<solvers::NullSolver>();
    else
      m.solver = solvers::make_solver(m.settings.solver);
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

      solvers::StepResult sr;
      if (t_stop > t) {
        sr = m.solver->step(t_stop);
      } else {  // a hit exactly at the current time (reached through an event): no step
        sr.t = t;
        sr.reached_stop = true;
      }
      m.nonfinite_block = -1;  // the step succeeded: earlier retries are forgiven
      // Dense output for output times strictly inside the step.
      while (m.out_k <= m.out_k_max && m.out_time(m.out_k) < sr.t) {
        const double to = m.out_time(m.out_k);
        m.solver->interpolate(to, m.xi);
        m.rs.t = to;
        m.rs.x = m.xi.data();
        m.compute_outputs(false, true);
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
    m.prepare(cd_->file.empty() ? cd_->name : cd_->file);
    m.rs.t = 0.0;
    m.compute_constants();
    m.major_step(false);
  }
  m.rhs(t, x.data(), xdot.data());
}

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
