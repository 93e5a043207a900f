#include "engine/analysis/linearize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <tuple>

#include "engine/infra/text.h"
#include "engine/output/output.h"
#include "engine/running/simulation.h"

namespace engine {

namespace {

[[noreturn]] void refuse(const CompiledDiagram& cd, const std::string& message,
                         const std::string& hint = "") {
  Diagnostic d;
  d.loc.file = cd.file.empty() ? cd.name : cd.file;
  d.message = message;
  d.hint = hint;
  throw DiagramError(d);
}

/// One input or output point: the output it names and its place in u or y.
struct Point {
  std::string address;
  int block = 0, output = 0;
  int offset = 0;  ///< in the signal buffer
  int size = 0;
  int first = 0;  ///< its first element in u or y
};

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
      refuse(cd, std::string(option) + " '" + a + "': no such signal in the diagram",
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

}  // namespace

LinearModel linearize(std::shared_ptr<const CompiledDiagram> diagram, const RunSettings& settings,
                      const LinearizeRequest& request) {
  ENGINE_DEMAND(diagram != nullptr);
  const CompiledDiagram& cd = *diagram;
  const EvalTables& tab = cd.tables;

  if (tab.num_xd > 0 || !cd.rates.empty()) {
    std::string blocks;
    int listed = 0;
    for (const BlockLayout& L : tab.blocks)
      if ((L.xd_size > 0 || L.rate >= 0) && listed < 5) {
        blocks += (listed++ ? ", '" : "'") + L.id + "'";
      }
    refuse(cd,
           "linearize takes continuous diagrams only; this one has discrete states or sample "
           "times (blocks " + blocks + ")");
  }
  if (!std::isfinite(request.at) || request.at < 0.0 || request.at > settings.t_end)
    refuse(cd, "--at " + text::format_number(request.at) + ": the operating point time must lie in [0, " +
                   text::format_number(settings.t_end) + "], the run's time span");

  LinearModel lm;
  lm.t = request.at;
  lm.state_names = cd.state_names;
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
      refuse(cd, "the run to the operating point t = " + text::format_number(request.at) +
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
      const Point p = resolve(cd, {address}, "the operating point's input", ignored).front();
      if (static_cast<int>(v.size()) != p.size)
        refuse(cd, "the operating point's input '" + address + "' has " + std::to_string(v.size()) +
                       " values; the signal has " + std::to_string(p.size));
      op_offsets.push_back({p.block, p.output, std::span<const double>(v)});
    }
  }
  const double t = request.at;
  lm.x = xop;

  // u at the operating point (an offset of zero) and the unperturbed evaluation.
  std::vector<double> xdot(static_cast<std::size_t>(nx)), x(xop.data(), xop.data() + nx);
  sim.derivatives(t, x, xdot);
  std::vector<double> u0(static_cast<std::size_t>(nu));
  for (const Point& p : in)
    std::copy_n(sim.signals().data() + p.offset, p.size, u0.begin() + p.first);

  std::vector<double> du(static_cast<std::size_t>(std::max(nu, 1)), 0.0);
  std::vector<Simulation::SignalOffset> offsets;
  for (const Point& p : in)
    offsets.push_back({p.block, p.output,
                       std::span<const double>(du.data() + p.first, static_cast<std::size_t>(p.size))});
  offsets.insert(offsets.end(), op_offsets.begin(), op_offsets.end());  // (an operating point's)

  // One evaluation: ẋ and y at (x, u0 + du).
  Eigen::VectorXd f(nx), g(ny);
  const auto evaluate = [&](Eigen::VectorXd& fo, Eigen::VectorXd& go) {
    sim.derivatives_with_offsets(t, x, offsets, xdot);
    for (int i = 0; i < nx; ++i) fo[i] = xdot[i];
    const double* sig = sim.signals().data();
    for (const Point& p : out)
      for (int j = 0; j < p.size; ++j) go[p.first + j] = sig[p.offset + j];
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

  lm.A.setZero(nx, nx);
  lm.B.setZero(nx, nu);
  lm.C.setZero(ny, nx);
  lm.D.setZero(ny, nu);
  for (int j = 0; j < nx; ++j)
    column(x[j], x[j], [&](const Eigen::VectorXd& cf, const Eigen::VectorXd& cg) {
      lm.A.col(j) = cf;
      lm.C.col(j) = cg;
    });
  for (int j = 0; j < nu; ++j)
    column(du[j], u0[j], [&](const Eigen::VectorXd& cf, const Eigen::VectorXd& cg) {
      lm.B.col(j) = cf;
      lm.D.col(j) = cg;
    });
  lm.error_estimate = err;

  for (const Point& p : in) {
    bool reaches = false;
    for (int j = p.first; j < p.first + p.size; ++j)
      reaches = reaches || (nx > 0 && lm.B.col(j).any()) || (ny > 0 && lm.D.col(j).any());
    if (!reaches)
      lm.warnings.push_back("input '" + p.address +
                            "' reaches no state and no output: its columns of B and D are zero");
  }
  return lm;
}

namespace {
std::string json_number(double v) { return std::isfinite(v) ? format_double(v) : "null"; }

std::string json_matrix(const Eigen::MatrixXd& M) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    s += i ? ",\n    [" : "\n    [";
    for (Eigen::Index j = 0; j < M.cols(); ++j) s += (j ? ", " : "") + json_number(M(i, j));
    s += "]";
  }
  return s + (M.rows() ? "\n  ]" : "]");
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
