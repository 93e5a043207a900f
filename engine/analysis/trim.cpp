#include "engine/analysis/trim.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <tuple>

#include "engine/analysis/refuse.h"
#include "engine/infra/text.h"
#include "engine/loading/expression.h"
#include "engine/output/output.h"
#include "engine/running/simulation.h"

namespace engine {

std::vector<double> parse_trim_value(const std::string& option, const std::string& text) {
  Value v;
  try {
    v = ExpressionScope().evaluate(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(option + ": '" + text +
                                "' is not a value (a number, an expression such as pi/4, or a "
                                "list such as [0, 1]): " + e.what());
  }
  std::vector<double> out(v.data(), v.data() + v.size());
  if (out.empty()) throw std::invalid_argument(option + ": '" + text + "' holds no value");
  for (double d : out)
    if (!std::isfinite(d))
      throw std::invalid_argument(option + ": '" + text + "' is not a finite value");
  return out;
}

namespace {

/// A signal address resolved: its output and where its value is in the signal buffer.
struct Signal {
  std::string address;
  int block = 0, output = 0, offset = 0, size = 0;
};

Signal resolve(const CompiledDiagram& cd, const std::string& address, const std::string& option) {
  Signal s;
  s.address = address;
  try {
    std::tie(s.block, s.output) = cd.find_output(address);
  } catch (const DiagramError&) {
    refuse_diagram(cd, option + ": '" + address + "' is no signal in the diagram",
           "a signal is 'block.port' with the block's qualified id, e.g. 'sub.gain.out'");
  }
  const int k = cd.tables.blocks[s.block].output_begin + s.output;
  s.offset = cd.tables.output_offset[k];
  s.size = cd.tables.output_shape[k].size();
  return s;
}

/// `values` for a target of n elements: one value broadcast, or n.
std::vector<double> fit(const CompiledDiagram& cd, const TrimFix& f, int n, const std::string& what) {
  if (f.values.size() == 1) return std::vector<double>(static_cast<std::size_t>(n), f.values[0]);
  if (static_cast<int>(f.values.size()) != n)
    refuse_diagram(cd, f.option + ": " + what + " has " + std::to_string(n) + " element" +
                   (n == 1 ? "" : "s") + " but " + std::to_string(f.values.size()) +
                   " values are given",
           "give one value (used for every element) or one per element");
  return f.values;
}

/// A block's state vector: its continuous states, then its discrete ones. Element j of it is
/// x[x_begin + j] for j < x_size, else xd[xd_begin + j - x_size].
int state_size(const BlockLayout& L) { return L.x_size + L.xd_size; }

/// The names of the discrete states, per element of xd: "blk.name[k]".
std::vector<std::string> discrete_state_names(const CompiledDiagram& cd) {
  std::vector<std::string> names(static_cast<std::size_t>(cd.tables.num_xd));
  for (const BlockLayout& L : cd.tables.blocks) {
    if (L.xd_size == 0) continue;
    const auto& decls = L.block->discrete_states();
    int at = L.xd_begin;
    for (std::size_t k = 0; k < decls.size(); ++k) {
      const int n = cd.tables.slot_size[L.discrete_slot_begin + static_cast<int>(k)];
      for (int j = 0; j < n && at < L.xd_begin + L.xd_size; ++j)
        names[static_cast<std::size_t>(at++)] =
            L.id + "." + decls[k].name + (n > 1 ? "[" + std::to_string(j + 1) + "]" : "");
    }
  }
  return names;
}

/// Where the unknowns and the equations are.
struct TrimProblem {
  const CompiledDiagram& cd;
  Simulation& sim;
  bool hit = false;  ///< evaluate as at a sample hit (the diagram has rates)
  std::vector<int> free_x, free_xd;  ///< indices into x and xd
  std::vector<Signal> inputs;
  std::vector<int> free_u;  ///< indices into u (the inputs' elements, in order)
  std::vector<Signal> fixed_outputs;
  std::vector<double> targets;  ///< per element of the fixed outputs
  // The point: every state and input value (the unknowns are written into them).
  std::vector<double> x, xd, u, xdot, xd_next;
  std::vector<Simulation::SignalOffset> offsets;
  int n = 0, m = 0;  ///< unknowns, equations

  TrimProblem(const CompiledDiagram& c, Simulation& s) : cd(c), sim(s) {}

  void set(const Eigen::VectorXd& z) {
    int k = 0;
    for (int i : free_x) x[static_cast<std::size_t>(i)] = z[k++];
    for (int i : free_xd) xd[static_cast<std::size_t>(i)] = z[k++];
    for (int i : free_u) u[static_cast<std::size_t>(i)] = z[k++];
  }
  Eigen::VectorXd get() const {
    Eigen::VectorXd z(n);
    int k = 0;
    for (int i : free_x) z[k++] = x[static_cast<std::size_t>(i)];
    for (int i : free_xd) z[k++] = xd[static_cast<std::size_t>(i)];
    for (int i : free_u) z[k++] = u[static_cast<std::size_t>(i)];
    return z;
  }
  /// The equations at z.
  void residual(const Eigen::VectorXd& z, Eigen::VectorXd& f) {
    set(z);
    if (hit)
      sim.sample_hit_with_offsets(0.0, x, xd, offsets, xdot, xd_next);
    else
      sim.derivatives_with_offsets(0.0, x, offsets, xdot);
    int k = 0;
    for (double d : xdot) f[k++] = d;
    for (std::size_t i = 0; i < xd.size(); ++i) f[k++] = xd_next[i] - xd[i];
    const std::span<const double> sig = sim.signals();
    std::size_t t = 0;
    for (const Signal& s : fixed_outputs)
      for (int j = 0; j < s.size; ++j) f[k++] = sig[static_cast<std::size_t>(s.offset + j)] - targets[t++];
  }
  /// Central differences, step cbrt(eps) max(|z_j|, 1).
  void jacobian(const Eigen::VectorXd& z, Eigen::MatrixXd& J) {
    const double h0 = std::cbrt(std::numeric_limits<double>::epsilon());
    Eigen::VectorXd zp = z, fp(m), fm(m);
    J.resize(m, n);
    for (int j = 0; j < n; ++j) {
      const double h = h0 * std::max(std::abs(z[j]), 1.0);
      zp[j] = z[j] + h;
      residual(zp, fp);
      zp[j] = z[j] - h;
      residual(zp, fm);
      J.col(j) = (fp - fm) / ((z[j] + h) - (z[j] - h));
      zp[j] = z[j];
    }
  }
};

// ---- KINSOL (square systems) --------------------------------------------------------------

struct KinsolData {
  TrimProblem* p = nullptr;
  Eigen::VectorXd z, f;
  Eigen::MatrixXd J;
  std::exception_ptr error;  ///< an evaluation that threw: rethrown after KINSOL returns
};

int kin_residual(N_Vector uv, N_Vector fv, void* user) {
  auto& d = *static_cast<KinsolData*>(user);
  try {
    d.z = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(uv), d.p->n);
    d.p->residual(d.z, d.f);
    Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(fv), d.p->m) = d.f;
    return d.f.allFinite() ? 0 : 1;
  } catch (const SimulationError&) {
    return 1;  // recoverable: the line search tries a shorter step
  } catch (...) {
    d.error = std::current_exception();
    return -1;  // unrecoverable: KINSOL stops
  }
}

int kin_jacobian(N_Vector uv, N_Vector, SUNMatrix Jm, void* user, N_Vector, N_Vector) {
  auto& d = *static_cast<KinsolData*>(user);
  try {
    d.z = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(uv), d.p->n);
    d.p->jacobian(d.z, d.J);
    for (int j = 0; j < d.p->n; ++j)
      for (int i = 0; i < d.p->m; ++i) SM_ELEMENT_D(Jm, i, j) = d.J(i, j);
    return 0;
  } catch (...) {
    d.error = std::current_exception();
    return -1;
  }
}

void kin_silent(int, const char*, const char*, char*, void*) {}

/// KINSOL's Newton iteration from z (updated to where it stopped); returns its iterations.
long solve_kinsol(TrimProblem& p, Eigen::VectorXd& z, double tolerance, int max_iterations) {
  SUNContext ctx = nullptr;
  if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("KINSOL: no SUNDIALS context");
  KinsolData d;
  d.p = &p;
  d.f.resize(p.m);
  N_Vector uv = N_VNew_Serial(p.n, ctx);
  N_Vector scale = N_VNew_Serial(p.n, ctx);
  SUNMatrix J = SUNDenseMatrix(p.n, p.n, ctx);
  SUNLinearSolver LS = SUNLinSol_Dense(uv, J, ctx);
  void* kmem = KINCreate(ctx);
  long iterations = 0;
  if (uv && scale && J && LS && kmem) {
    std::copy_n(z.data(), p.n, N_VGetArrayPointer(uv));
    N_VConst(1.0, scale);
    KINInit(kmem, kin_residual, uv);
    KINSetUserData(kmem, &d);
    KINSetErrHandlerFn(kmem, kin_silent, nullptr);
    KINSetPrintLevel(kmem, 0);
    KINSetFuncNormTol(kmem, tolerance * 1e-3);
    KINSetScaledStepTol(kmem, 1e-15);
    KINSetNumMaxIters(kmem, max_iterations);
    KINSetMaxSetupCalls(kmem, 1);  // a fresh Jacobian at every iteration: exact Newton
    KINSetLinearSolver(kmem, LS, J);
    KINSetJacFn(kmem, kin_jacobian);
    KINSol(kmem, uv, KIN_LINESEARCH, scale, scale);  // its flag: the residual is checked below
    long nni = 0;
    KINGetNumNonlinSolvIters(kmem, &nni);
    iterations = nni;
    z = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(uv), p.n);
  }
  KINFree(&kmem);
  SUNLinSolFree(LS);
  SUNMatDestroy(J);
  N_VDestroy(scale);
  N_VDestroy(uv);
  SUNContext_Free(&ctx);
  if (d.error) std::rethrow_exception(d.error);
  return iterations;
}

// ---- Gauss-Newton with minimum-norm steps (any shape) -------------------------------------

long solve_gauss_newton(TrimProblem& p, Eigen::VectorXd& z, double tolerance, int max_iterations) {
  Eigen::VectorXd f(p.m), ft(p.m), zt(p.n);
  Eigen::MatrixXd J;
  p.residual(z, f);
  long it = 0;
  for (; it < max_iterations; ++it) {
    if (p.m == 0 || f.cwiseAbs().maxCoeff() <= tolerance * 1e-3) break;
    p.jacobian(z, J);
    const Eigen::VectorXd step = -J.completeOrthogonalDecomposition().solve(f);
    if (!step.allFinite() || step.norm() == 0.0) break;
    double lambda = 1.0;
    bool improved = false;
    for (int k = 0; k < 40; ++k, lambda /= 2) {
      zt = z + lambda * step;
      try {
        p.residual(zt, ft);
      } catch (const SimulationError&) {  // a point where the diagram fails: a shorter step
        continue;
      }
      if (ft.allFinite() && ft.squaredNorm() < f.squaredNorm()) {
        improved = true;
        break;
      }
    }
    if (!improved) break;
    const bool tiny = (zt - z).cwiseAbs().maxCoeff() <=
                      1e-15 * std::max(1.0, z.cwiseAbs().maxCoeff());
    z = zt;
    f = ft;
    if (tiny) break;
  }
  return it;
}

}  // namespace

TrimResult trim(std::shared_ptr<const CompiledDiagram> diagram, const RunSettings& settings,
                const TrimRequest& request) {
  ENGINE_DEMAND(diagram != nullptr);
  const CompiledDiagram& cd = *diagram;
  const EvalTables& tab = cd.tables;
  Simulation sim(diagram, settings);
  TrimProblem p(cd, sim);
  p.hit = !cd.rates.empty() || tab.num_xd > 0;
  p.x.assign(cd.x0.data(), cd.x0.data() + tab.num_x);
  p.xd.assign(cd.xd0.data(), cd.xd0.data() + tab.num_xd);
  p.xdot.assign(static_cast<std::size_t>(tab.num_x), 0.0);
  p.xd_next.assign(static_cast<std::size_t>(tab.num_xd), 0.0);

  // Fixed states.
  std::vector<char> fixed_x(static_cast<std::size_t>(tab.num_x), 0);
  std::vector<char> fixed_xd(static_cast<std::size_t>(tab.num_xd), 0);
  for (const TrimFix& f : request.fix_states) {
    std::string id = f.target;
    int k = 0;  // 1-based element, when `element`
    bool element = false;
    if (!id.empty() && id.back() == ']') {
      const auto open = id.rfind('[');
      const std::string index = open == std::string::npos ? "" : id.substr(open + 1, id.size() - open - 2);
      const bool digits = !index.empty() && index.size() < 9 &&
                          std::all_of(index.begin(), index.end(),
                                      [](char c) { return c >= '0' && c <= '9'; });
      if (!digits)
        refuse_diagram(cd, f.option + ": '" + f.target + "' is not ID or ID[k]",
               "k is a whole number from 1, e.g. pend.theta[1]");
      k = std::stoi(index);
      element = true;
      id = id.substr(0, open);
    }
    const int b = cd.find_block(id);
    if (b < 0) refuse_diagram(cd, f.option + ": no block '" + id + "' in the diagram",
                      "give the block's qualified id, e.g. sub.integ");
    const BlockLayout& L = tab.blocks[b];
    const int n = state_size(L);
    if (n == 0) refuse_diagram(cd, f.option + ": block '" + id + "' has no states");
    if (element && (k < 1 || k > n))
      refuse_diagram(cd, f.option + ": block '" + id + "' has " + std::to_string(n) + " state" +
                     (n == 1 ? "" : "s") + "; [" + std::to_string(k) + "] is out of range",
             "k runs from 1 to " + std::to_string(n));
    const int first = element ? k - 1 : 0, count = element ? 1 : n;
    const std::vector<double> v =
        fit(cd, f, count, element ? "'" + f.target + "'" : "the state vector of block '" + id + "'");
    for (int j = 0; j < count; ++j) {
      const int e = first + j;
      if (e < L.x_size) {
        p.x[static_cast<std::size_t>(L.x_begin + e)] = v[static_cast<std::size_t>(j)];
        fixed_x[static_cast<std::size_t>(L.x_begin + e)] = 1;
      } else {
        p.xd[static_cast<std::size_t>(L.xd_begin + e - L.x_size)] = v[static_cast<std::size_t>(j)];
        fixed_xd[static_cast<std::size_t>(L.xd_begin + e - L.x_size)] = 1;
      }
    }
  }
  // The first evaluation's major step (block memory) at the start point, the fixes included.
  sim.set_initial_state(Eigen::Map<const Eigen::VectorXd>(p.x.data(), tab.num_x),
                        Eigen::Map<const Eigen::VectorXd>(p.xd.data(), tab.num_xd));
  for (int i = 0; i < tab.num_x; ++i)
    if (!fixed_x[static_cast<std::size_t>(i)]) p.free_x.push_back(i);
  for (int i = 0; i < tab.num_xd; ++i)
    if (!fixed_xd[static_cast<std::size_t>(i)]) p.free_xd.push_back(i);

  // Inputs, free or fixed.
  int nu = 0;
  std::vector<int> input_first;
  for (const std::string& a : request.inputs) {
    for (const Signal& s : p.inputs)
      if (s.address == a) refuse_diagram(cd, "--input '" + a + "' is given twice");
    p.inputs.push_back(resolve(cd, a, "--input"));
    input_first.push_back(nu);
    nu += p.inputs.back().size;
  }
  p.u.assign(static_cast<std::size_t>(nu), 0.0);
  std::vector<char> fixed_u(static_cast<std::size_t>(nu), 0);
  for (const TrimFix& f : request.fix_inputs) {
    std::size_t i = 0;
    while (i < p.inputs.size() && p.inputs[i].address != f.target) ++i;
    if (i == p.inputs.size())
      refuse_diagram(cd, f.option + ": '" + f.target + "' is not among the --input points",
             "name it with --input " + f.target + " too");
    const std::vector<double> v = fit(cd, f, p.inputs[i].size, "input '" + f.target + "'");
    for (int j = 0; j < p.inputs[i].size; ++j) {
      p.u[static_cast<std::size_t>(input_first[i] + j)] = v[static_cast<std::size_t>(j)];
      fixed_u[static_cast<std::size_t>(input_first[i] + j)] = 1;
    }
  }
  for (int i = 0; i < nu; ++i)
    if (!fixed_u[static_cast<std::size_t>(i)]) p.free_u.push_back(i);
  for (std::size_t i = 0; i < p.inputs.size(); ++i)
    p.offsets.push_back({p.inputs[i].block, p.inputs[i].output,
                         std::span<const double>(p.u.data() + input_first[i],
                                                 static_cast<std::size_t>(p.inputs[i].size))});

  // Fixed outputs and reported ones.
  for (const TrimFix& f : request.fix_outputs) {
    p.fixed_outputs.push_back(resolve(cd, f.target, f.option));
    const std::vector<double> v = fit(cd, f, p.fixed_outputs.back().size, "signal '" + f.target + "'");
    p.targets.insert(p.targets.end(), v.begin(), v.end());
  }
  std::vector<Signal> reported = p.fixed_outputs;
  for (const std::string& a : request.outputs) {
    Signal s = resolve(cd, a, "--output");
    if (std::none_of(reported.begin(), reported.end(),
                     [&](const Signal& r) { return r.address == a; }))
      reported.push_back(s);
  }

  p.n = static_cast<int>(p.free_x.size() + p.free_xd.size() + p.free_u.size());
  p.m = tab.num_x + tab.num_xd + static_cast<int>(p.targets.size());

  TrimResult result;
  if (p.n == 0 && p.m > 0)
    result.warnings.push_back("every state and input is fixed: the point is only evaluated");
  if (p.m == 0)
    result.warnings.push_back("the diagram has no states and no --fix-output: nothing to solve");

  Eigen::VectorXd z = p.get(), f(p.m);
  long iterations = 0;
  std::string method = "gauss-newton";
  const auto max_norm = [&](const Eigen::VectorXd& v) {
    return v.size() ? v.cwiseAbs().maxCoeff() : 0.0;
  };
  if (p.n > 0 && p.n == p.m) {
    method = "kinsol";
    const Eigen::VectorXd start = z;
    iterations = solve_kinsol(p, z, request.tolerance, request.max_iterations);
    p.residual(z, f);
    if (!(max_norm(f) <= request.tolerance)) {
      // KINSOL stopped short (a singular Jacobian, a line search that failed): the
      // least-squares iteration goes on from where it stopped (from the start if that point
      // is not finite); the better point is kept.
      Eigen::VectorXd z1 = f.allFinite() ? z : start, f1(p.m);
      iterations += solve_gauss_newton(p, z1, request.tolerance, request.max_iterations);
      p.residual(z1, f1);
      if (f1.allFinite() && (!f.allFinite() || f1.squaredNorm() <= f.squaredNorm())) {
        z = z1;
        method = "kinsol, then gauss-newton";
      }
    }
  } else if (p.n > 0) {
    iterations = solve_gauss_newton(p, z, request.tolerance, request.max_iterations);
  }
  p.residual(z, f);  // the signals at the point (and p.x, p.xd, p.u set to it)

  OperatingPoint& op = result.op;
  op.t = 0.0;
  op.residual = max_norm(f);
  op.converged = std::isfinite(op.residual) && op.residual <= request.tolerance;
  op.iterations = static_cast<int>(iterations);
  op.method = method;
  for (const BlockLayout& L : tab.blocks) {
    if (state_size(L) == 0) continue;
    std::vector<double> v(p.x.begin() + L.x_begin, p.x.begin() + L.x_begin + L.x_size);
    v.insert(v.end(), p.xd.begin() + L.xd_begin, p.xd.begin() + L.xd_begin + L.xd_size);
    op.states.emplace_back(L.id, std::move(v));
  }
  for (std::size_t i = 0; i < p.inputs.size(); ++i)
    op.inputs.emplace_back(p.inputs[i].address,
                           std::vector<double>(p.u.begin() + input_first[i],
                                               p.u.begin() + input_first[i] + p.inputs[i].size));
  const std::span<const double> sig = sim.signals();
  for (const Signal& s : reported)
    op.outputs.emplace_back(s.address, std::vector<double>(sig.begin() + s.offset,
                                                           sig.begin() + s.offset + s.size));

  if (!op.converged) {
    const std::vector<std::string> xd_names = discrete_state_names(cd);
    std::vector<std::pair<double, std::string>> eqs;
    int k = 0;
    for (int i = 0; i < tab.num_x; ++i, ++k)
      eqs.emplace_back(std::abs(f[k]), "d/dt " + cd.state_names[static_cast<std::size_t>(i)] +
                                           " = " + format_double(f[k]));
    for (int i = 0; i < tab.num_xd; ++i, ++k)
      eqs.emplace_back(std::abs(f[k]), "update - value of " + xd_names[static_cast<std::size_t>(i)] +
                                           " = " + format_double(f[k]));
    for (const Signal& s : p.fixed_outputs)
      for (int j = 0; j < s.size; ++j, ++k)
        eqs.emplace_back(std::abs(f[k]), s.address +
                                             (s.size > 1 ? "[" + std::to_string(j + 1) + "]" : "") +
                                             " - target = " + format_double(f[k]));
    std::stable_sort(eqs.begin(), eqs.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (std::isnan(a.first) && !std::isnan(b.first));
    });
    for (std::size_t i = 0; i < eqs.size() && i < 10; ++i) result.worst.push_back(eqs[i].second);
  }
  return result;
}

namespace {

std::string json_vector(const std::vector<double>& v, bool scalar_if_one) {
  if (scalar_if_one && v.size() == 1) return json_number(v[0]);
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_number(v[i]);
  return s + "]";
}

std::string json_map(const NamedValues& m, bool scalar_if_one) {
  if (m.empty()) return "{}";
  std::string s = "{";
  for (std::size_t i = 0; i < m.size(); ++i)
    s += (i ? ",\n    " : "\n    ") + json_string(m[i].first) + ": " +
         json_vector(m[i].second, scalar_if_one);
  return s + "\n  }";
}
}  // namespace

std::string operating_point_json(const OperatingPoint& op) {
  std::string s = "{\n";
  s += "  \"states\": " + json_map(op.states, false) + ",\n";
  s += "  \"inputs\": " + json_map(op.inputs, true) + ",\n";
  s += "  \"outputs\": " + json_map(op.outputs, true) + ",\n";
  s += "  \"residual\": " + json_number(op.residual) + ",\n";
  s += "  \"t\": " + json_number(op.t) + ",\n";
  s += std::string("  \"converged\": ") + (op.converged ? "true" : "false") + ",\n";
  s += "  \"iterations\": " + std::to_string(op.iterations) + ",\n";
  s += "  \"method\": " + json_string(op.method) + "\n";
  return s + "}\n";
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> initial_state_of(const CompiledDiagram& cd,
                                                             const OperatingPoint& op,
                                                             const std::string& source) {
  const EvalTables& tab = cd.tables;
  const auto fail = [&](const std::string& message, const std::string& hint = "") {
    Diagnostic d;
    d.loc.file = source;
    d.message = message;
    d.hint = hint;
    throw DiagramError(d);
  };
  Eigen::VectorXd x = cd.x0, xd = cd.xd0;
  std::vector<char> seen(tab.blocks.size(), 0);
  for (const auto& [id, v] : op.states) {
    const int b = cd.find_block(id);
    if (b < 0 || state_size(tab.blocks[b]) == 0)
      fail("\"states\" \"" + id + "\": " +
               (b < 0 ? std::string("no block of that id in ") : "the block has no states in ") +
               (cd.file.empty() ? cd.name : cd.file),
           "an operating point belongs to the diagram it was found for");
    const BlockLayout& L = tab.blocks[b];
    if (static_cast<int>(v.size()) != state_size(L))
      fail("\"states\" \"" + id + "\": the block has " + std::to_string(state_size(L)) +
           " state" + (state_size(L) == 1 ? "" : "s") + " but " + std::to_string(v.size()) +
           " value" + (v.size() == 1 ? " is" : "s are") + " given");
    if (seen[b]) fail("\"states\" \"" + id + "\" is given twice");
    seen[b] = 1;
    for (int j = 0; j < L.x_size; ++j) x[L.x_begin + j] = v[static_cast<std::size_t>(j)];
    for (int j = 0; j < L.xd_size; ++j)
      xd[L.xd_begin + j] = v[static_cast<std::size_t>(L.x_size + j)];
  }
  for (std::size_t b = 0; b < tab.blocks.size(); ++b)
    if (state_size(tab.blocks[b]) > 0 && !seen[b])
      fail("\"states\" has no \"" + tab.blocks[b].id + "\": every block with states needs its "
           "state vector");
  return {x, xd};
}

}  // namespace engine
