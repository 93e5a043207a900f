#include "engine/running/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/model/eval.h"
#include "engine/compiling/jacobian_pattern.h"
#include "engine/loading/conditional.h"
#include "engine/running/failure_report.h"
#include "engine/running/workspace.h"
#include "solvers/cvode_solver.h"
#include "solvers/null_solver.h"

namespace engine {

namespace {
// What a run reports when a block throws something that is not a std::exception.
constexpr const char* kNotAnException = "threw an exception that is not a std::exception";
}  // namespace

// ---- the run ----------------------------------------------------------------------------

struct Simulation::Impl {
  const CompiledDiagram& cd;
  const EvalTables& tab;
  RunSettings settings;
  std::unique_ptr<solvers::Solver> solver;
  solvers::OdeSystem system;

  // Run state: the workspace (one per simulation; the model is shared), its buffers by name;
  // the engine's own part is ws.run. All allocated once, before the loop
  // (engine/running/workspace.h lists what lives there).
  Workspace ws;
  std::vector<double>& signals;
  std::vector<double>& x;
  std::vector<double>& xd;
  std::vector<double>& mem;
  std::vector<int>& g_fired;
  std::unique_ptr<bool[]>& rate_hit;
  RunState& rs;

  // The time grid of the settings, validated once.
  TimeGrid time_grid;
  bool grid_ready = false;

  // What the run reports: its rows (to the log and the sink) and its counters.
  RowWriter writer;
  RunStats stats;
  std::function<void(double, double)> progress;
  bool prepared = false;

  Impl(const CompiledDiagram& c, RunSettings s)
      : cd(c),
        tab(c.tables),
        settings(std::move(s)),
        ws(c),
        signals(ws.signals),
        x(ws.x),
        xd(ws.xd),
        mem(ws.mem),
        g_fired(ws.g_fired),
        rate_hit(ws.rate_hit),
        rs(ws.rs) {}

  /// The time grid, validated once (throws DiagramError before anything runs).
  const TimeGrid& grid() {
    if (!grid_ready) {
      time_grid = plan_time_grid(cd, settings);
      grid_ready = true;
    }
    return time_grid;
  }

  /// Tick grid, buffers and log, before a run (or a standalone derivative evaluation).
  void prepare(bool for_run) {
    const TimeGrid& gr = grid();
    stats = RunStats{};
    // The workspace at the model's initial values, at the start of the grid.
    ws.start_run(gr);
    apply_initial_state();
    any_switched_on = false;  // (a run that failed inside a major step may have left it set)
    writer.prepare(cd, settings.loc, for_run, gr.out_k_max + 1);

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
    ws.run.current_block = e.block;
    const int k = L.output_begin + e.output;
    Eval ev(tab, rs, e.block);
    L.block->outputs()[e.output].calc(*L.block, ev,
                                      VectorRef(rs.signals + tab.output_offset[k],
                                                tab.output_shape[k].size()));
  }

  /// The continuous outputs through the execution plan: kernels inline, the rest generic.
  /// With enabled or triggered subsystems, `group` (the plan's per-step groups) skips the
  /// steps of those that do not run now (run_plan_gated).
  void run_plan(const std::vector<PlanStep>& steps, const std::vector<int>& group) {
    if (!cd.groups.empty()) {
      run_plan_gated(steps, group);
      return;
    }
    run_plan_steps(cd.plan, steps, rs.signals, PlanBuffers{rs.signals, rs.x, rs.xd, rs.mem, rs.t},
                   [this](const PlanStep& st) {
                     const PlanGeneric& g = cd.plan.generics[st.c];
                     ws.run.current_block = g.block_index;
                     (*g.calc)(*g.block, Eval(tab, rs, g.block_index),
                               VectorRef(rs.signals + st.y, st.n));
                   });
  }

  // Out of line: a diagram without groups keeps run_plan's code as it was.
  [[gnu::noinline]] void run_plan_gated(const std::vector<PlanStep>& steps,
                                        const std::vector<int>& group) {
    run_plan_steps(cd.plan, steps, group, ws.group_active.data(), rs.signals,
                   PlanBuffers{rs.signals, rs.x, rs.xd, rs.mem, rs.t},
                   [this](const PlanStep& st) {
                     const PlanGeneric& g = cd.plan.generics[st.c];
                     ws.run.current_block = g.block_index;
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
    ws.run.roots_valid = false;
    ++stats.row_subset_evaluations;
    if (!cd.plan.rows.empty())
      run_plan(cd.plan.rows, cd.plan.rows_group);
    ws.run.current_block = -1;
  }

  /// Minor evaluation: the continuous outputs. Major step: also the discrete outputs of the
  /// rates that hit now. Constant outputs are computed once, by compute_constants(). A major
  /// step at which no rate hits computes exactly the minor outputs (cd.order's entries of rate
  /// -1 are minor_order), so it runs the plan too, with rs.major set for the generic steps.
  void compute_outputs(bool major, bool only_minor) {
    const bool groups = !cd.groups.empty();
    ++rs.pass;  // t, x or memory may have changed: every cache is stale
    ws.run.roots_valid = false;
    if (!only_minor && major) {
      only_minor = !any_switched_on;
      for (std::size_t r = 0; r < cd.rates.size(); ++r) only_minor = only_minor && !rate_hit[r];
    }
    if (only_minor) {
      if (settings.generic_calc) {
        for (const int i : cd.minor_order)
          if (!groups || outputs_run(cd.order[i].block)) calc_output(cd.order[i]);
      } else {
        run_plan(cd.plan.minor, cd.plan.minor_group);
      }
    } else {
      for (const ExecEntry& e : cd.order) {
        if (e.rate == -2) continue;
        if (e.rate >= 0 && !(major && rate_hit[e.rate]) &&
            !(major && any_switched_on && switched_on(e.block)))
          continue;
        if (groups && !outputs_run(e.block)) continue;
        calc_output(e);
      }
    }
    ws.run.current_block = -1;
  }

  void compute_constants() {
    ++rs.pass;
    for (const ExecEntry& e : cd.order)
      if (e.rate == -2) calc_output(e);
    ws.run.current_block = -1;
  }

  int rhs(double t, const double* xs, double* xdot) {
    ++stats.rhs_calls;
    rs.t = t;
    rs.x = xs;
    rs.major = false;
    compute_outputs(false, true);
    const auto derivatives = [&](int b) {
      const BlockLayout& L = tab.blocks[b];
      ws.run.current_block = b;
      Eval ev(tab, rs, b);
      L.block->calc_derivatives(ev, VectorRef(xdot + L.x_begin, L.x_size));
    };
    const bool groups = !cd.groups.empty();
    if (settings.generic_calc) {
      for (int b : cd.state_blocks)
        if (!groups || outputs_run(b)) derivatives(b);
    } else if (!groups) {
      run_plan_steps(cd.plan, cd.plan.derivatives, xdot,
                     PlanBuffers{rs.signals, rs.x, rs.xd, rs.mem, rs.t},
                     [&](const PlanStep& st) { derivatives(st.a); });
    } else {  // a disabled subsystem's derivatives are not computed: hold_disabled_states
      derivatives_gated(xdot);
    }
    ws.run.current_block = -1;
    if (groups) hold_disabled_states(xdot);
    bool finite = true;  // no early exit: the check runs as one vector loop
    for (int i = 0; i < tab.num_x; ++i) finite &= std::isfinite(xdot[i]);
    return finite ? solvers::kCallbackOk : report_nonfinite(t, xdot);
  }

  // ---- enabled and triggered subsystems (engine/loading/conditional.h) --------------------

  /// The derivative steps of the blocks that run now (out of line, as run_plan_gated).
  [[gnu::noinline]] void derivatives_gated(double* xdot) {
    run_plan_steps(cd.plan, cd.plan.derivatives, cd.plan.derivatives_group,
                   ws.group_active.data(), xdot, PlanBuffers{rs.signals, rs.x, rs.xd, rs.mem, rs.t},
                   [&](const PlanStep& st) {
                     const BlockLayout& L = tab.blocks[st.a];
                     ws.run.current_block = st.a;
                     L.block->calc_derivatives(Eval(tab, rs, st.a),
                                               VectorRef(xdot + L.x_begin, L.x_size));
                   });
  }

  /// Whether block b runs now: outside every conditional subsystem, or in an active one.
  bool block_active(int b) const {
    const int g = cd.block_group[b];
    return g < 0 || ws.group_active[g] != 0;
  }

  /// Whether block b's outputs, derivatives and zero crossings are computed now
  /// (CompiledDiagram::calc_group; with groups only).
  bool outputs_run(int b) const {
    const int g = cd.calc_group[b];
    return g < 0 || ws.group_active[g] != 0;
  }

  /// A group switched on at this major step (update_groups) has its discrete blocks' outputs
  /// computed from their states, hit or not: they were not computed while it did not run.
  bool any_switched_on = false;
  bool switched_on(int b) const {
    const int g = cd.calc_group[b];
    return g >= 0 && ws.group_switched_on[g] != 0;
  }

  /// The continuous states of a disabled subsystem stay where they are.
  void hold_disabled_states(double* xdot) const {
    for (std::size_t i = 0; i < cd.groups.size(); ++i) {
      const ConditionGroup& g = cd.groups[i];
      if (!ws.group_active[i] && g.x_end > g.x_begin)
        std::fill(xdot + g.x_begin, xdot + g.x_end, 0.0);
    }
  }

  /// The zero crossings of a subsystem that does not run are off: a constant, never crossing
  /// (its switch restarts the solver, so the jump to it or back is no crossing).
  void silence_disabled_crossings(double* g_out) const {
    for (std::size_t i = 0; i < cd.groups.size(); ++i) {
      const ConditionGroup& g = cd.groups[i];
      if (ws.group_active[i]) continue;
      std::fill(g_out + g.g_begin, g_out + g.cg_begin, 1.0);
      std::fill(g_out + g.cg_end, g_out + g.g_end, 1.0);
    }
  }

  /// Every group's status from its control block's flag (parents first): an enabled group
  /// runs while its flag is set, a triggered one at the major step of its trigger, both only
  /// while their parent runs. A group enabled again with on_enable="reset" has its states and
  /// memory put back to their initial values. Returns true when a status changed.
  bool update_groups() {
    bool changed = false;
    for (std::size_t i = 0; i < cd.groups.size(); ++i) {
      const ConditionGroup& g = cd.groups[i];
      bool on = g.kind == SubsystemCondition::Kind::kEnabled ? mem[g.flag] > 0.5
                                                             : mem[g.flag] == rs.t;
      if (g.parent >= 0) on = on && ws.group_active[g.parent] != 0;
      if (on == (ws.group_active[i] != 0)) continue;
      ws.group_active[i] = on ? 1 : 0;
      changed = true;
      if (on && g.kind == SubsystemCondition::Kind::kEnabled) {  // (triggered: no rates)
        ws.group_switched_on[i] = 1;
        any_switched_on = true;
      }
      if (on && g.reset_states) reset_group(g);
    }
    return changed;
  }

  void reset_group(const ConditionGroup& g) {
    for (int b = g.first; b < g.end; ++b) {
      if (b == g.control) continue;
      const BlockLayout& L = tab.blocks[b];
      std::copy_n(cd.x0.data() + L.x_begin, L.x_size, x.data() + L.x_begin);
      std::copy_n(cd.xd0.data() + L.xd_begin, L.xd_size, xd.data() + L.xd_begin);
      std::copy_n(cd.mem0.data() + L.mem_begin, L.mem_size, mem.data() + L.mem_begin);
    }
  }

  /// At a trigger: the discrete states of the triggered subsystem's blocks. Then the trigger
  /// is over: the subsystem's blocks are not evaluated again before its next trigger (their
  /// outputs keep the values of this one).
  void update_triggered() {
    for (std::size_t i = 0; i < cd.groups.size(); ++i) {
      const ConditionGroup& g = cd.groups[i];
      if (!ws.group_active[i] || g.kind != SubsystemCondition::Kind::kTriggered) continue;
      for (int b : g.discrete) {
        const BlockLayout& L = tab.blocks[b];
        ws.run.current_block = b;
        Eval ev(tab, rs, b);
        L.block->update_discrete(ev, VectorRef(xd.data() + L.xd_begin, L.xd_size));
      }
      ws.group_active[i] = 0;
    }
    ws.run.current_block = -1;
  }

  /// A non-finite derivative: remember which (for the error message), ask for a retry.
  [[gnu::noinline, gnu::cold]] int report_nonfinite(double t, const double* xdot) {
    note_nonfinite(cd, ws.run, t, xdot);
    return solvers::kCallbackRecoverable;
  }

  int roots(double t, const double* xs, double* gout) {
    rs.t = t;
    rs.x = xs;
    rs.major = false;
    compute_outputs(false, true);
    ws.run.roots_valid = true;
    ws.run.roots_t = t;
    std::copy(xs, xs + tab.num_x, ws.run.roots_x.begin());
    eval_zero_crossings(gout);
    return solvers::kCallbackOk;
  }

  void write_row(double t) {
    if (!writer.logging()) return;  // a standalone derivative evaluation logs nothing
    writer.write(t, rs, stats.output_rows);
  }

  double out_time(long long k) const { return ws.run.tick.time(k * ws.run.out_ticks); }

  /// The zero-crossing functions at the signals as they are now, into `out` (num_g values).
  void eval_zero_crossings(double* out) {
    const bool groups = !cd.groups.empty();
    for (int b : cd.zc_blocks) {
      if (groups && !outputs_run(b)) continue;  // silenced below
      const BlockLayout& L = tab.blocks[b];
      ws.run.current_block = b;
      Eval ev(tab, rs, b);
      L.block->calc_zero_crossings(ev, VectorRef(out + L.g_begin, L.g_size));
    }
    ws.run.current_block = -1;
    if (groups) silence_disabled_crossings(out);
  }

  /// A located crossing (g_fired) says on which side of zero its function ended the solver's
  /// step. When this major step moved the function (a held output of a hit, or memory that an
  /// earlier update pass changed) back strictly to the side it came from, the crossing is
  /// undone: it is cleared, and the block decides from its inputs as they are now, as at a
  /// major step without an event. A function this step did not change keeps its crossing, so a
  /// value a rounding error short of zero at a located root still counts as crossed.
  void drop_undone_crossings() {
    eval_zero_crossings(ws.run.g.data());
    for (int i = 0; i < tab.num_g; ++i) {
      if (g_fired[i] == 0 || ws.run.g[i] == ws.run.g_pre[i]) continue;
      if ((g_fired[i] > 0 && ws.run.g[i] < 0.0) || (g_fired[i] < 0 && ws.run.g[i] > 0.0))
        g_fired[i] = 0;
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
          ws.run.held[h++] = rs.signals[tab.output_offset[k] + j];
      }
    }
    // CVODE evaluated the zero-crossing functions at the end of the step it has just taken:
    // when nothing hit or fired, the signals already hold this point's outputs (same t, same
    // state bit for bit, memory unchanged since; no output reads whether the step is major).
    const auto reuse = [&] {
      return settings.reuse_root_outputs && !any_hit && ws.run.roots_valid &&
             ws.run.roots_t == rs.t &&
             std::all_of(g_fired.begin(), g_fired.end(), [](int f) { return f == 0; }) &&
             std::equal(ws.run.roots_x.begin(), ws.run.roots_x.end(), x.begin(),
                        [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; });
    };
    // The outputs at this point are read by major-step blocks, the held outputs of a hit, an
    // event's blocks, an output row at this time and the final values (the last step); a
    // major step with none of them (a continuous diagram between output times) leaves them
    // to the next evaluation, which computes every output it reads.
    const bool row_now = ws.run.out_k <= ws.run.out_k_max && out_time(ws.run.out_k) == rs.t;
    const bool fired = std::any_of(g_fired.begin(), g_fired.end(), [](int f) { return f != 0; });
    const bool needed = any_hit || row_now || !cd.major_blocks.empty() || rs.t >= settings.t_end ||
                        fired;
    if (fired) {
      // The zero-crossing functions as the solver saw them when it located the crossing:
      // the outputs at (t, x) before this step's hits and memory updates. Without a hit they
      // are also this major step's first outputs.
      compute_outputs(false, true);
      eval_zero_crossings(ws.run.g_pre.data());
      if (any_hit) {
        compute_outputs(true, false);
        drop_undone_crossings();
      }
    } else if (!needed) {
      ++stats.major_outputs_skipped;
      ws.run.roots_valid = false;
    } else if (reuse()) {
      ++stats.major_outputs_reused;
    } else {
      compute_outputs(true, false);
    }
    bool restart = false;
    const bool groups = !cd.groups.empty();
    if (groups) update_groups();  // a trigger of the last major step is over
    for (int iter = 0;; ++iter) {
      if (fired && iter > 0) drop_undone_crossings();  // memory changed in the pass before
      bool changed = false;
      for (int b : cd.major_blocks) {
        if (groups && !block_active(b)) continue;
        ws.run.current_block = b;
        Eval ev(tab, rs, b);
        MajorStep m(tab, rs, x.data(), b);
        changed = tab.blocks[b].block->update_major(ev, m) || changed;
        restart = restart || m.state_reset();
        if (hard && m.state_reset()) *hard = true;
      }
      ws.run.current_block = -1;
      if (groups && update_groups()) changed = true;  // a switch: states may be reset too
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
          if (ws.run.held[h2++] != rs.signals[tab.output_offset[k] + j]) restart = true;
      }
    }
    // Log at this time if it is an output time (after the hit outputs).
    if (row_now) {  // out_k and rs.t are unchanged since
      write_row(rs.t);
      ++ws.run.out_k;
    }
    if (any_hit) {
      for (std::size_t r = 0; r < cd.rates.size(); ++r) {
        if (!rate_hit[r]) continue;
        ++stats.discrete_hits;
        for (int b : cd.discrete_blocks[r]) {
          const BlockLayout& L = tab.blocks[b];
          if (L.xd_size == 0 || (groups && !block_active(b))) continue;
          ws.run.current_block = b;
          Eval ev(tab, rs, b);
          L.block->update_discrete(ev, VectorRef(xd.data() + L.xd_begin, L.xd_size));
        }
      }
      ws.run.current_block = -1;
    }
    if (groups) update_triggered();
    if (any_switched_on) {
      std::fill(ws.group_switched_on.begin(), ws.group_switched_on.end(), 0);
      any_switched_on = false;
    }
    rs.major = false;
    return restart;
  }

  /// One evaluation through each output's calc function, with additive offsets on some
  /// outputs (Simulation::derivatives_with_offsets, sample_hit_with_offsets): the outputs
  /// computed at every minor evaluation (`hit`: every output that is not constant, as at a hit
  /// of every rate), each followed by its offsets, then ẋ, then (`hit`) the discrete updates in
  /// place in xd. A constant output is computed once, before: its offsets are added to its slot
  /// for the evaluation and its value is put back afterwards.
  void evaluate_with_offsets(double t, const double* xs,
                             std::span<const Simulation::SignalOffset> offs, double* xdot,
                             bool hit) {
    ++stats.rhs_calls;
    rs.t = t;
    rs.x = xs;
    rs.major = false;
    ++rs.pass;
    ws.run.roots_valid = false;
    const bool groups = !cd.groups.empty();
    const auto slot = [&](const Simulation::SignalOffset& o) {
      return rs.signals + tab.output_offset[tab.blocks[o.block].output_begin + o.output];
    };
    const auto add = [&](const Simulation::SignalOffset& o) {
      double* y = slot(o);
      for (std::size_t j = 0; j < o.du.size(); ++j) y[j] += o.du[j];
    };
    std::vector<double> saved;  // constant outputs' values, restored below
    std::vector<char> is_constant(offs.size(), 0);
    for (std::size_t i = 0; i < offs.size(); ++i)
      for (const ExecEntry& e : cd.order)
        if (e.rate == -2 && e.block == offs[i].block && e.output == offs[i].output) {
          is_constant[i] = 1;
          const double* y = slot(offs[i]);
          saved.insert(saved.end(), y, y + offs[i].du.size());
          add(offs[i]);
        }
    const auto restore = [&] {  // the last saved first: two offsets on one output undo in turn
      std::size_t at = saved.size();
      for (std::size_t i = offs.size(); i-- > 0;)
        if (is_constant[i]) {
          double* y = slot(offs[i]);
          at -= offs[i].du.size();
          for (std::size_t j = 0; j < offs[i].du.size(); ++j) y[j] = saved[at + j];
        }
    };
    const auto output = [&](const ExecEntry& e) {
      if (groups && !outputs_run(e.block)) return;
      calc_output(e);
      for (const Simulation::SignalOffset& o : offs)
        if (o.block == e.block && o.output == e.output) add(o);
    };
    try {
      if (hit) {
        for (const ExecEntry& e : cd.order)
          if (e.rate != -2) output(e);
      } else {
        for (const int i : cd.minor_order) output(cd.order[i]);
      }
      for (int b : cd.state_blocks) {
        if (groups && !outputs_run(b)) continue;
        const BlockLayout& L = tab.blocks[b];
        ws.run.current_block = b;
        L.block->calc_derivatives(Eval(tab, rs, b), VectorRef(xdot + L.x_begin, L.x_size));
      }
      if (hit)
        for (const std::vector<int>& blocks : cd.discrete_blocks)
          for (int b : blocks) {
            const BlockLayout& L = tab.blocks[b];
            if (L.xd_size == 0 || (groups && !block_active(b))) continue;
            ws.run.current_block = b;
            L.block->update_discrete(Eval(tab, rs, b),
                                     VectorRef(xd.data() + L.xd_begin, L.xd_size));
          }
    } catch (...) {
      restore();
      throw;
    }
    restore();
    ws.run.current_block = -1;
    if (groups) hold_disabled_states(xdot);
  }

  int rhs_with_offsets(double t, const double* xs, std::span<const Simulation::SignalOffset> offs,
                       double* xdot) {
    evaluate_with_offsets(t, xs, offs, xdot, false);
    bool finite = true;
    for (int i = 0; i < tab.num_x; ++i) finite &= std::isfinite(xdot[i]);
    return finite ? solvers::kCallbackOk : report_nonfinite(t, xdot);
  }

  // ---- operating points (Simulation::set_initial_state, sample_hit_with_offsets) ----------

  Eigen::VectorXd initial_x, initial_xd;  ///< overrides of the model's initial states (empty: none)

  void apply_initial_state() {
    if (initial_x.size() > 0) std::copy_n(initial_x.data(), tab.num_x, x.begin());
    if (initial_xd.size() > 0) std::copy_n(initial_xd.data(), tab.num_xd, xd.begin());
  }

  void hit_with_offsets(double t, const double* xs, std::span<const Simulation::SignalOffset> offs,
                        double* xdot) {
    evaluate_with_offsets(t, xs, offs, xdot, true);
  }

  SimulationError make_error(const std::string& flag, int flag_value, double t,
                             const std::string& detail) const {
    return failure_report(cd, rs, ws.run, solver.get(), flag, flag_value, t, detail);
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
  RunBuffers& state = m.ws.run;  // where the run is on its grid (engine/running/workspace.h)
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
    result.log = std::move(m.writer.log);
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
      m.rate_hit[r] = state.next_hit[r] == 0;
      any_hit = any_hit || m.rate_hit[r];
    }
    m.major_step(any_hit);
    for (std::size_t r = 0; r < cd.rates.size(); ++r) {
      if (m.rate_hit[r]) state.next_hit[r] += state.rate_period[r];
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
      for (long long nh : state.next_hit)
        if (hit_tick < 0 || nh < hit_tick) hit_tick = nh;
      double t_stop = t_end;
      if (hit_tick >= 0 && state.tick.time(hit_tick) < t_end) t_stop = state.tick.time(hit_tick);
      if (rows_at_major_steps && state.out_k <= state.out_k_max) {
        const double to = m.out_time(state.out_k);
        if (to > t && to < t_stop) t_stop = to;
      }

      solvers::StepResult sr;
      if (t_stop > t) {
        sr = m.solver->step(t_stop);
      } else {  // a hit exactly at the current time (reached through an event): no step
        sr.t = t;
        sr.reached_stop = true;
      }
      state.nonfinite_block = -1;  // the step succeeded: earlier retries are forgiven
      // Dense output for output times strictly inside the step.
      while (state.out_k <= state.out_k_max) {
        const double to = m.out_time(state.out_k);
        if (!(to < sr.t))
          break;
        m.solver->interpolate(to, state.xi);
        m.rs.t = to;
        m.rs.x = state.xi.data();
        m.compute_row_outputs();
        m.write_row(to);
        ++state.out_k;
      }
      t = sr.t;
      const auto xs = m.solver->state();
      std::copy(xs.begin(), xs.end(), m.x.begin());
      m.rs.t = t;
      // Which rates hit, which zero crossings fired.
      any_hit = false;
      if (sr.reached_stop && hit_tick >= 0 && t == state.tick.time(hit_tick)) {
        for (std::size_t r = 0; r < cd.rates.size(); ++r) {
          m.rate_hit[r] = state.next_hit[r] == hit_tick;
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
        if (m.rate_hit[r]) state.next_hit[r] += state.rate_period[r];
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
  } catch (...) {  // a block (a plugin's, say) threw something else: still name it, keep the rows
    fail(m.make_error("", 0, m.rs.t, kNotAnException));
  }
  return finish();
}

void Simulation::derivatives(double t, std::span<const double> x, std::span<double> xdot) {
  derivatives_with_offsets(t, x, {}, xdot);
}

void Simulation::derivatives_with_offsets(double t, std::span<const double> x,
                                          std::span<const SignalOffset> offsets,
                                          std::span<double> xdot) {
  Impl& m = *impl_;
  ENGINE_DEMAND(static_cast<int>(x.size()) == cd_->tables.num_x);
  ENGINE_DEMAND(static_cast<int>(xdot.size()) == cd_->tables.num_x);
  for (const SignalOffset& o : offsets) {
    ENGINE_DEMAND(o.block >= 0 && o.block < cd_->num_blocks());
    const int k = cd_->tables.blocks[o.block].output_begin + o.output;
    ENGINE_DEMAND(static_cast<int>(o.du.size()) == cd_->tables.output_shape[k].size());
  }
  if (!m.prepared) {
    m.prepare(false);
    m.rs.t = 0.0;
    m.compute_constants();
    // the first major step as a run takes it: the rates with zero offset hit at t0
    bool any_hit = false;
    for (std::size_t r = 0; r < m.cd.rates.size(); ++r) {
      m.rate_hit[r] = m.ws.run.next_hit[r] == 0;
      any_hit = any_hit || m.rate_hit[r];
    }
    m.major_step(any_hit);
    for (std::size_t r = 0; r < m.cd.rates.size(); ++r) m.rate_hit[r] = false;
  }
  int rc = solvers::kCallbackOk;
  m.ws.run.nonfinite_block = -1;
  try {
    rc = offsets.empty() ? m.rhs(t, x.data(), xdot.data())
                         : m.rhs_with_offsets(t, x.data(), offsets, xdot.data());
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {  // a block failed: name it (current_block)
    const SimulationError err = m.make_error("", 0, t, e.what());
    m.ws.run.current_block = -1;
    throw err;
  } catch (...) {
    const SimulationError err = m.make_error("", 0, t, kNotAnException);
    m.ws.run.current_block = -1;
    throw err;
  }
  if (rc != solvers::kCallbackOk) {  // a non-finite derivative: name its block and state
    const SimulationError err = m.make_error("", 0, t, "");
    m.ws.run.nonfinite_block = -1;
    throw err;
  }
}

std::span<const double> Simulation::signals() const { return impl_->signals; }
Workspace& Simulation::workspace() { return impl_->ws; }

void Simulation::set_initial_state(Eigen::VectorXd x0, Eigen::VectorXd xd0) {
  ENGINE_DEMAND(x0.size() == 0 || x0.size() == cd_->tables.num_x);
  ENGINE_DEMAND(xd0.size() == 0 || xd0.size() == cd_->tables.num_xd);
  impl_->initial_x = std::move(x0);
  impl_->initial_xd = std::move(xd0);
}

void Simulation::sample_hit_with_offsets(double t, std::span<const double> x,
                                         std::span<const double> xd,
                                         std::span<const SignalOffset> offsets,
                                         std::span<double> xdot, std::span<double> xd_next) {
  Impl& m = *impl_;
  const EvalTables& tab = cd_->tables;
  ENGINE_DEMAND(static_cast<int>(x.size()) == tab.num_x);
  ENGINE_DEMAND(static_cast<int>(xdot.size()) == tab.num_x);
  ENGINE_DEMAND(static_cast<int>(xd.size()) == tab.num_xd);
  ENGINE_DEMAND(static_cast<int>(xd_next.size()) == tab.num_xd);
  for (const SignalOffset& o : offsets) {
    ENGINE_DEMAND(o.block >= 0 && o.block < cd_->num_blocks());
    const int k = tab.blocks[o.block].output_begin + o.output;
    ENGINE_DEMAND(static_cast<int>(o.du.size()) == tab.output_shape[k].size());
  }
  if (!m.prepared) {
    m.prepare(false);
    m.rs.t = 0.0;
    m.compute_constants();
    m.major_step(false);
  }
  std::copy(xd.begin(), xd.end(), m.xd.begin());
  try {
    m.hit_with_offsets(t, x.data(), offsets, xdot.data());
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {  // a block failed: name it (current_block)
    const SimulationError err = m.make_error("", 0, t, e.what());
    m.ws.run.current_block = -1;
    throw err;
  } catch (...) {
    const SimulationError err = m.make_error("", 0, t, kNotAnException);
    m.ws.run.current_block = -1;
    throw err;
  }
  std::copy(m.xd.begin(), m.xd.end(), xd_next.begin());
  bool finite = true;
  for (int i = 0; i < tab.num_x; ++i) finite = finite && std::isfinite(xdot[i]);
  if (!finite) {  // a non-finite derivative: name its block and state
    note_nonfinite(*cd_, m.ws.run, t, xdot.data());
    const SimulationError err = m.make_error("", 0, t, "");
    m.ws.run.nonfinite_block = -1;
    throw err;
  }
}

void Simulation::set_row_sink(RowSink* sink) { impl_->writer.sink = sink; }
void Simulation::set_keep_log(bool keep) { impl_->writer.keep_log = keep; }
const TimeGrid& Simulation::time_grid() { return impl_->grid(); }
std::vector<std::string> Simulation::columns() const { return log_columns(*cd_); }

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
