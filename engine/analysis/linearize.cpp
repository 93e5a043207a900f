#include "engine/analysis/linearize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <tuple>

#include "engine/analysis/linearize_internal.h"
#include "engine/analysis/refuse.h"
#include "engine/infra/text.h"
#include "engine/output/output.h"
#include "engine/running/simulation.h"
#include "engine/running/workspace.h"

namespace engine {

namespace {

using linearize_detail::Point;
using linearize_detail::Problem;

std::vector<Point> resolve(const CompiledDiagram& cd, const std::vector<std::string>& addresses,
                           const char* option, std::vector<std::string>& names) {
  std::vector<Point> points;
  int at = 0;
  for (const std::string& a : addresses) {
    Point p;
    p.address = a;
    try {
      std::tie(p.block, p.output) = cd.find_output(a);
    } catch (const DiagramError&) {
      refuse_diagram(cd, std::string(option) + " '" + a + "': no such signal in the diagram",
             "a signal is 'block.port' with the block's qualified id, e.g. 'sub.gain.out'");
    }
    const int k = cd.tables.blocks[p.block].output_begin + p.output;
    p.offset = cd.tables.output_offset[k];
    p.size = cd.tables.output_shape[k].size();
    p.first = at;
    at += p.size;
    if (p.size == 1) {
      names.push_back(a);
    } else {
      for (int j = 0; j < p.size; ++j) names.push_back(a + "[" + std::to_string(j + 1) + "]");
    }
    points.push_back(p);
  }
  return points;
}

/// The period of the model: 0 (continuous), or H, checked against every discrete block.
double model_period(const CompiledDiagram& cd, const LinearizeRequest& request) {
  const EvalTables& tab = cd.tables;
  const double h = request.sample_time;
  if (!std::isfinite(h) || h < 0.0)
    refuse_diagram(cd, "--sample-time " + text::format_number(h) +
                   ": the sample time of a discrete model must be a positive number of seconds");
  const bool discrete = tab.num_xd > 0 || !cd.rates.empty();
  if (!discrete) return h;
  double base = h;
  if (base == 0.0) {
    for (const Rate& r : cd.rates)
      if (r.period > 0.0 && (base == 0.0 || r.period < base)) base = r.period;
    if (base == 0.0)
      refuse_diagram(cd, "the diagram has discrete states but no sample time to linearize them at",
             "give --sample-time H");
  }
  for (const BlockLayout& L : tab.blocks) {
    if (L.rate < 0) continue;
    const double period = cd.rates[L.rate].period;
    if (std::abs(period - base) > 1e-12 * base)
      refuse_diagram(cd,
             "--sample-time " + text::format_number(base) + ": block '" + L.id + "' (" +
                 L.block->type() + ") runs every " + text::format_number(period) +
                 " s; a discrete model has one sample time, and every discrete block must run "
                 "at it",
             "give --sample-time " + text::format_number(period) +
                 ", or make the blocks' periods equal");
  }
  // The model steps from one sampling instant to the next: every discrete block must sample
  // at the same instants, at the same offset within the period (a block at another offset
  // holds its output over part of a period, which one step of the model cannot state).
  const BlockLayout* first = nullptr;
  double first_offset = 0.0;
  for (const BlockLayout& L : tab.blocks) {
    if (L.rate < 0) continue;
    const double offset = std::fmod(cd.rates[L.rate].offset, cd.rates[L.rate].period);
    if (!first) {
      first = &L;
      first_offset = offset;
    } else if (std::abs(offset - first_offset) > 1e-12 * base) {
      refuse_diagram(cd,
             "block '" + L.id + "' (" + L.block->type() + ") samples at offset " +
                 text::format_number(offset) + " s within its period, block '" + first->id +
                 "' (" + first->block->type() + ") at " + text::format_number(first_offset) +
                 " s; a discrete model steps from one sampling instant to the next, and every "
                 "discrete block must sample at the same instants",
             "give the discrete blocks the same offset");
    }
  }
  return base;
}

/// The dense route: central differences of the whole diagram's x' and y, one state or input
/// at a time (LinearizeRequest::Method::kDense).
void dense(const Problem& p, LinearModel& lm) {
  const CompiledDiagram& cd = p.cd;
  Simulation& sim = p.sim;
  const int nx = cd.tables.num_x, nu = p.nu, ny = p.ny;
  const double t = p.t;
  std::vector<double>& x = p.x;
  std::vector<double> xdot(static_cast<std::size_t>(nx));
  std::vector<double> u0(static_cast<std::size_t>(nu));
  for (const Point& pt : p.in)
    std::copy_n(sim.signals().data() + pt.offset, pt.size, u0.begin() + pt.first);

  std::vector<double> du(static_cast<std::size_t>(std::max(nu, 1)), 0.0);
  std::vector<Simulation::SignalOffset> offsets;
  for (const Point& pt : p.in)
    offsets.push_back({pt.block, pt.output,
                       std::span<const double>(du.data() + pt.first, static_cast<std::size_t>(pt.size))});
  offsets.insert(offsets.end(), p.op_offsets.begin(), p.op_offsets.end());  // (an operating point's)

  // One evaluation: ẋ and y at (x, u0 + du).
  const auto evaluate = [&](Eigen::VectorXd& fo, Eigen::VectorXd& go) {
    sim.derivatives_with_offsets(t, x, offsets, xdot);
    for (int i = 0; i < nx; ++i) fo[i] = xdot[i];
    const double* sig = sim.signals().data();
    for (const Point& pt : p.out)
      for (int j = 0; j < pt.size; ++j) go[pt.first + j] = sig[pt.offset + j];
  };
  // Central difference of (f, g) along one variable, at step h: column j of [A; C] or [B; D].
  Eigen::VectorXd fp(nx), fm(nx), gp(ny), gm(ny);
  const auto central = [&](double& v, double h, Eigen::VectorXd& col_f, Eigen::VectorXd& col_g) {
    const double v0 = v;
    v = v0 + h;
    evaluate(fp, gp);
    v = v0 - h;
    evaluate(fm, gm);
    v = v0;
    // the step actually taken (v0 + h - v0 may differ from h in floating point)
    const double step = (v0 + h) - (v0 - h);
    col_f = (fp - fm) / step;
    col_g = (gp - gm) / step;
  };
  const double h0 = std::cbrt(std::numeric_limits<double>::epsilon());
  double err = 0.0;
  const auto column = [&](double& v, double scale, auto&& store) {
    const double h = h0 * std::max(std::abs(scale), 1.0);
    Eigen::VectorXd f1(nx), g1(ny), f2(nx), g2(ny);
    central(v, h, f1, g1);
    central(v, h / 2, f2, g2);
    if (nx > 0) err = std::max(err, (f1 - f2).cwiseAbs().maxCoeff());
    if (ny > 0) err = std::max(err, (g1 - g2).cwiseAbs().maxCoeff());
    store((4.0 * f2 - f1) / 3.0, (4.0 * g2 - g1) / 3.0);
  };

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nx, nx), B = Eigen::MatrixXd::Zero(nx, nu);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(ny, nx), D = Eigen::MatrixXd::Zero(ny, nu);
  for (int j = 0; j < nx; ++j)
    column(x[j], x[j], [&](const Eigen::VectorXd& cf, const Eigen::VectorXd& cg) {
      A.col(j) = cf;
      C.col(j) = cg;
    });
  for (int j = 0; j < nu; ++j)
    column(du[j], u0[j], [&](const Eigen::VectorXd& cf, const Eigen::VectorXd& cg) {
      B.col(j) = cf;
      D.col(j) = cg;
    });
  sim.derivatives(t, x, xdot);  // the signals back to the point's
  lm.A = A.sparseView();
  lm.B = B.sparseView();
  lm.C = C.sparseView();
  lm.D = D.sparseView();
  lm.error_estimate = err;
  lm.state_names = cd.state_names;
  lm.x = Eigen::Map<const Eigen::VectorXd>(x.data(), nx);
}

/// "block 'ID' (TYPE) is not differentiable at the operating point: TEXT" for every block
/// that runs there and says so.
void nondifferentiable_warnings(const CompiledDiagram& cd, Workspace& ws, double t,
                                std::vector<std::string>& warnings) {
  const EvalTables& tab = cd.tables;
  ws.rs.t = t;
  ++ws.rs.pass;
  for (int b = 0; b < cd.num_blocks(); ++b) {
    if (!cd.groups.empty()) {
      const int g = cd.calc_group[b];
      if (g >= 0 && !ws.group_active[g]) continue;
    }
    const BlockLayout& L = tab.blocks[b];
    const std::string why = L.block->nondifferentiable(Eval(tab, ws.rs, b));
    if (!why.empty())
      warnings.push_back("block '" + L.id + "' (" + L.block->type() +
                         ") is not differentiable at the operating point: " + why);
  }
}

}  // namespace

LinearModel linearize(std::shared_ptr<const CompiledDiagram> diagram, const RunSettings& settings,
                      const LinearizeRequest& request) {
  ENGINE_DEMAND(diagram != nullptr);
  const CompiledDiagram& cd = *diagram;
  const EvalTables& tab = cd.tables;

  if (!std::isfinite(request.at) || request.at < 0.0 || request.at > settings.t_end)
    refuse_diagram(cd, "--at " + text::format_number(request.at) + ": the operating point time must lie in [0, " +
                   text::format_number(settings.t_end) + "], the run's time span");
  const double h = model_period(cd, request);
  if (h > 0.0 && request.method == LinearizeRequest::Method::kDense)
    refuse_diagram(cd, "the dense route linearizes continuous models only; this one is discrete (sample "
               "time " + text::format_number(h) + ")");

  LinearModel lm;
  lm.t = request.at;
  const std::vector<Point> in = resolve(cd, request.inputs, "--input", lm.input_names);
  const std::vector<Point> out = resolve(cd, request.outputs, "--output", lm.output_names);
  const int nx = tab.num_x;
  const int nu = static_cast<int>(lm.input_names.size());
  const int ny = static_cast<int>(lm.output_names.size());

  // The operating point: the run's state at `at` (t = 0: the initial state after the first
  // major step, which the first evaluation performs), with the run's memory there.
  RunSettings s = settings;
  if (request.at > 0.0) s.t_end = request.at;
  Simulation sim(diagram, s);
  Eigen::VectorXd xop = cd.x0;
  if (request.at > 0.0) {
    sim.set_keep_log(false);
    const RunResult r = sim.run();
    if (!r.completed)
      refuse_diagram(cd, "the run to the operating point t = " + text::format_number(request.at) +
                     " did not complete:\n  " +
                     std::string(r.error ? r.error->what() : "interrupted"));
    xop = sim.final_state();
  }
  // An operating point from trim: its states, its inputs as constant offsets (op_offsets).
  std::vector<Simulation::SignalOffset> op_offsets;
  if (request.op) {
    const auto [x0, xd0] = initial_state_of(cd, *request.op, request.op->source);
    sim.set_initial_state(x0, xd0);
    xop = x0;
    lm.t = request.op->t;
    for (const auto& [address, v] : request.op->inputs) {
      std::vector<std::string> ignored;
      const Point pt = resolve(cd, {address}, "the operating point's input", ignored).front();
      if (static_cast<int>(v.size()) != pt.size)
        refuse_diagram(cd, "the operating point's input '" + address + "' has " + std::to_string(v.size()) +
                       " values; the signal has " + std::to_string(pt.size));
      op_offsets.push_back({pt.block, pt.output, std::span<const double>(v)});
    }
  }
  const double t = request.op ? request.op->t : request.at;

  // The unperturbed evaluation: the signals are the run's at the point (with an operating
  // point's input offsets added where they are read).
  std::vector<double> xdot(static_cast<std::size_t>(nx)), x(xop.data(), xop.data() + nx);
  sim.derivatives_with_offsets(t, x, op_offsets, xdot);
  // A constant output keeps its own value across evaluations; the local Jacobians read the
  // point from the signal buffer, so an offset on one is written there for them.
  if (!op_offsets.empty()) {
    double* signals = sim.workspace().signals.data();
    for (const Simulation::SignalOffset& o : op_offsets)
      for (const ExecEntry& e : cd.order)
        if (e.rate == -2 && e.block == o.block && e.output == o.output) {
          double* y = signals + tab.output_offset[tab.blocks[o.block].output_begin + o.output];
          for (std::size_t j = 0; j < o.du.size(); ++j) y[j] += o.du[j];
        }
  }

  const Problem p{cd, sim, t, x, in, out, nu, ny, h, op_offsets};
  if (request.method == LinearizeRequest::Method::kDense)
    dense(p, lm);
  else
    linearize_detail::compose(p, lm);
  nondifferentiable_warnings(cd, sim.workspace(), t, lm.warnings);

  for (const Point& pt : in) {
    bool reaches = false;
    for (int j = pt.first; j < pt.first + pt.size; ++j) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(lm.B, j); it && !reaches; ++it)
        reaches = it.value() != 0.0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(lm.D, j); it && !reaches; ++it)
        reaches = it.value() != 0.0;
    }
    if (!reaches)
      lm.warnings.push_back("input '" + pt.address +
                            "' reaches no state and no output: its columns of B and D are zero");
  }
  return lm;
}

namespace {

/// A sparse matrix as a list of dense rows (row by row through a row-major copy, so a large
/// sparse matrix is written without forming it densely).
std::string json_matrix(const Eigen::SparseMatrix<double>& M) {
  const Eigen::SparseMatrix<double, Eigen::RowMajor> R(M);
  std::string s = "[";
  for (Eigen::Index i = 0; i < R.rows(); ++i) {
    s += i ? ",\n    [" : "\n    [";
    Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(R, i);
    for (Eigen::Index j = 0; j < R.cols(); ++j) {
      double v = 0.0;
      if (it && it.col() == j) {
        v = it.value();
        ++it;
      }
      if (j) s += ", ";
      s += v == 0.0 ? std::string("0") : json_number(v);
    }
    s += "]";
  }
  return s + (R.rows() ? "\n  ]" : "]");
}

std::string json_names(const std::vector<std::string>& names) {
  std::string s = "[";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + json_string(names[i]);
  return s + "]";
}
}  // namespace

std::string linear_model_json(const LinearModel& m) {
  std::string s = "{\n";
  s += "  \"A\": " + json_matrix(m.A) + ",\n";
  s += "  \"B\": " + json_matrix(m.B) + ",\n";
  s += "  \"C\": " + json_matrix(m.C) + ",\n";
  s += "  \"D\": " + json_matrix(m.D) + ",\n";
  s += "  \"states\": " + json_names(m.state_names) + ",\n";
  s += "  \"inputs\": " + json_names(m.input_names) + ",\n";
  s += "  \"outputs\": " + json_names(m.output_names) + ",\n";
  s += "  \"t\": " + json_number(m.t) + ",\n";
  s += "  \"sample_time\": " + json_number(m.sample_time) + ",\n";
  s += "  \"error_estimate\": " + json_number(m.error_estimate) + "\n";
  return s + "}\n";
}

}  // namespace engine
