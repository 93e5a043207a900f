#include "report/analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "blocksim/blocksim.h"
#include "engine/output/output.h"
#include "plot/figure.h"
#include "plot/gnuplot.h"
#include "report/html.h"

namespace report {
namespace {

namespace fs = std::filesystem;
using cd = std::complex<double>;

std::string g17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string value_text(const Eigen::MatrixXd& v) {
  if (v.size() == 1) return g17(v(0, 0));
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? " " : "") + g17(v.data()[i]);
  return s + "]";
}

/// "[50 50 50]", "0.02", "-0.5235987756" as numbers (a row).
Eigen::MatrixXd parse_value_text(const std::string& text, bool& ok) {
  std::string t = text;
  for (char& c : t)
    if (c == '[' || c == ']' || c == ',' || c == ';') c = ' ';
  std::istringstream in(t);
  std::vector<double> v;
  std::string tok;
  ok = true;
  while (in >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') ok = false;
    v.push_back(x);
  }
  if (v.empty()) ok = false;
  Eigen::MatrixXd m(1, static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) m(0, static_cast<Eigen::Index>(i)) = v[i];
  return m;
}

double scalar(const std::vector<UsedParam>& used, const std::string& name) {
  for (const auto& u : used)
    if (u.name == name) return u.value(0, 0);
  throw std::logic_error("analysis: no parameter " + name);
}

Eigen::Vector3d vec3(const std::vector<UsedParam>& used, const std::string& name) {
  for (const auto& u : used)
    if (u.name == name) {
      if (u.value.size() == 1) return Eigen::Vector3d::Constant(u.value(0, 0));
      if (u.value.size() == 3) return Eigen::Vector3d(u.value.data()[0], u.value.data()[1], u.value.data()[2]);
      throw std::runtime_error("analysis: parameter " + u.path + " = " + u.text +
                               ": expected 1 or 3 values");
    }
  throw std::logic_error("analysis: no parameter " + name);
}

std::vector<std::pair<std::string, std::string>> sets_of(const std::vector<UsedParam>& used) {
  std::vector<std::pair<std::string, std::string>> s;
  for (const auto& u : used) s.emplace_back(u.name, u.text);
  return s;
}

/// Smallest singular value of M (the min(rows, cols)-th); with `v`, the last right singular
/// vector (for a square M, the null vector when M is singular).
double sigma_min(const Eigen::MatrixXcd& M, Eigen::VectorXcd* v = nullptr) {
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(M, Eigen::ComputeFullV);
  if (v) *v = svd.matrixV().col(M.cols() - 1);
  return svd.singularValues()[std::min(M.rows(), M.cols()) - 1];
}

std::vector<double> logspace(double lo, double hi, int per_decade) {
  std::vector<double> w;
  const int n = static_cast<int>(std::lround((hi - lo) * per_decade));
  for (int k = 0; k <= n; ++k) w.push_back(std::pow(10.0, lo + (hi - lo) * k / n));
  return w;
}

/// Pair each analytic root with the nearest numeric eigenvalue not yet taken; `numeric` is
/// reordered to follow `analytic`. Returns the largest distance.
double pair_roots(const std::vector<cd>& analytic, std::vector<cd>& numeric) {
  std::vector<cd> out;
  std::vector<bool> used(numeric.size(), false);
  double worst = 0.0;
  for (const cd& a : analytic) {
    std::size_t best = numeric.size();
    for (std::size_t j = 0; j < numeric.size(); ++j)
      if (!used[j] && (best == numeric.size() || std::abs(numeric[j] - a) < std::abs(numeric[best] - a)))
        best = j;
    if (best == numeric.size()) return std::numeric_limits<double>::infinity();
    used[best] = true;
    out.push_back(numeric[best]);
    worst = std::max(worst, std::abs(numeric[best] - a));
  }
  numeric = out;
  return worst;
}

}  // namespace

std::vector<UsedParam> read_params(const std::string& experiment,
                                   const std::vector<std::pair<std::string, std::string>>& paths) {
  const auto d = blocksim::Model::read(experiment);
  const engine::ParameterTable& t = *d->parameters;
  std::vector<UsedParam> out;
  for (const auto& [name, path] : paths) {
    const engine::ParameterEntry* e = t.find(path);
    if (!e)
      throw std::runtime_error(experiment + ": no parameter '" + path +
                               "' (the analysis reads its " + name + " there)");
    UsedParam u{name, path, {}, {}};
    if (e->kind == engine::ParameterEntry::Kind::kParam && e->type == "number" && e->number.size() > 0) {
      u.value = e->number;
    } else {
      bool ok = false;
      u.value = parse_value_text(e->value, ok);
      if (!ok)
        throw std::runtime_error(experiment + ": parameter '" + path + "' = '" + e->value +
                                 "': expected a number (the analysis reads its " + name + " there)");
    }
    u.text = value_text(u.value);
    out.push_back(std::move(u));
  }
  return out;
}

// ---- Fig 7.5 ---------------------------------------------------------------------------------------

std::complex<double> steering_loop_hand(const SteeringGains& g, double w) {
  const cd s(0.0, w);
  const cd C = g.kp + g.ki / s + g.kd * g.n * s / (s + g.n);
  return C * g.K * (s + g.K_ff) / (s * (g.tau * s + 1.0));
}

StateSpace loop_from_sensitivity(const StateSpace& T) {
  if (T.D.rows() != 1 || T.D.cols() != 1 || T.D(0, 0) == 0.0)
    throw std::runtime_error("analysis: the closed loop seen from the command has D = 0 "
                             "(the input point is not where the output is read)");
  const double d = T.D(0, 0);
  StateSpace L;
  L.A = T.A - T.B * T.C / d;
  L.B = T.B / d;
  L.C = -T.C / d;
  L.D = Eigen::MatrixXd::Constant(1, 1, 1.0 / d - 1.0);
  return L;
}

bool SteeringLoopResult::pass() const {
  return max_rel_diff <= tol && (!has_lowpass || max_rel_diff_f <= tol) &&
         (!has_sampled || max_rel_diff_d <= tol) && op_command < gains.limit &&
         (run_max_command < 0 || run_max_command < gains.limit);
}

std::complex<double> steering_loop_sampled_hand(const SteeringGains& g, double tau_f, double h,
                                                double pid_period, double w) {
  if (!(h > 0.0)) throw std::invalid_argument("steering_loop_sampled_hand: the period h must be > 0");
  if (pid_period != 0.0 && pid_period != h)
    throw std::invalid_argument("steering_loop_sampled_hand: a PID period " + g17(pid_period) +
                                " s other than 0 (continuous) or the loop's " + g17(h) + " s");
  const double th = w * h;
  const cd z = std::polar(1.0, th);
  const double sh = std::sin(0.5 * th);
  const cd zm1(-2.0 * sh * sh, std::sin(th));  // z - 1 without cancellation at small w h
  const double tau = g.tau, a = std::exp(-h / tau), K = g.K;
  // ZOH of K/(s (tau s + 1)): K (h/(z-1) - tau + tau (z-1)/(z-a))
  const cd z1 = K * (h / zm1 - tau + tau * zm1 / (z - a));
  cd G;
  if (pid_period == 0.0) {
    G = g.kp * z1;
    if (g.ki != 0.0)  // ZOH of K/(s^2 (tau s + 1))
      G += g.ki * K *
           (h * h * (z + 1.0) / (2.0 * zm1 * zm1) - tau * h / zm1 + tau * tau - tau * tau * zm1 / (z - a));
    if (g.kd != 0.0) {  // ZOH of K n/((s + n)(tau s + 1))
      const double b = 1.0 / tau, n = g.n, p = std::exp(-n * h);
      if (n == b)
        throw std::invalid_argument("steering_loop_sampled_hand: n = 1/tau (a double pole) is not written here");
      G += g.kd * K * n / tau *
           (1.0 / (n * b) + zm1 / (n * (n - b) * (z - p)) - zm1 / (b * (n - b) * (z - a)));
    }
  } else {
    const cd C = g.kp + g.ki * h / zm1 + g.kd * g.n * zm1 / (zm1 + g.n * h);
    G = C * z1;
  }
  const double gf = -std::expm1(-h / tau_f);
  const cd F = gf / (zm1 + gf);
  const cd M = g.K_ff + zm1 / (h * z);
  return G * F * M;
}

std::complex<double> steering_loop_lowpass_hand(const SteeringGains& g, double tau_f, double w) {
  return steering_loop_hand(g, w) / (tau_f * cd(0.0, w) + 1.0);
}

OpenLoop open_loop_at(const blocksim::Model& m, const std::string& point, double sample_time) {
  OpenLoop o;
  o.T = m.linearize({point}, {point}, 0.0, {}, sample_time);
  const double h = o.T.sample_time;
  const Eigen::MatrixXd A(o.T.A), B(o.T.B), C(o.T.C), D(o.T.D);
  o.L = loop_from_sensitivity({A, B, C, D});
  o.margins = engine::lti::margins(o.L.A, o.L.B, o.L.C, o.L.D, h);
  const Eigen::Index n = A.rows();
  const double scale = std::max(1.0, A.norm() + B.norm() + C.norm());
  for (const auto& p : engine::lti::poles(A, h)) {
    LoopPole lp{p, true, ""};
    const Eigen::MatrixXcd M = A.cast<cd>() - p.value * Eigen::MatrixXcd::Identity(n, n);
    Eigen::MatrixXcd ctrb(n, n + 1), obsv(n + 1, n);
    ctrb << M, B.cast<cd>();
    obsv << M, C.cast<cd>();
    Eigen::VectorXcd v;
    sigma_min(M, &v);
    Eigen::Index k = 0;
    v.cwiseAbs().maxCoeff(&k);
    lp.state = o.T.state_names.at(static_cast<std::size_t>(k));
    lp.reached = sigma_min(ctrb) > 1e-9 * scale && sigma_min(obsv) > 1e-9 * scale;
    o.poles.push_back(lp);
  }
  return o;
}

namespace {

/// The loop of `m` opened at its command: T (cmd -> cmd), L = 1/T - 1, margins, poles with
/// whether the command reaches them.
void open_loop(const blocksim::Model& m, engine::LinearModel& T, StateSpace& L,
               engine::lti::Margins& margins, std::vector<LoopPole>& poles) {
  OpenLoop o = open_loop_at(m, "loop.limiter.out");
  T = std::move(o.T);
  L = std::move(o.L);
  margins = o.margins;
  poles = std::move(o.poles);
}

/// arg(a) - arg(b) in degrees, wrapped to (-180, 180].
double phase_diff(cd a, cd b) {
  double d = std::arg(a / b) * 180.0 / std::acos(-1.0);
  return d;
}

}  // namespace

SteeringLoopResult analyse_steering_loop(const std::string& diagram, const std::string& experiment,
                                         bool run_experiment, const std::string& lowpass,
                                         const std::string& sampled) {
  SteeringLoopResult r;
  r.experiment = experiment;
  r.used = read_params(experiment, {{"K_ff", "loop.loop_1.K_ff"},
                                    {"kp", "loop.loop_1.kp"},
                                    {"ki", "loop.loop_1.ki"},
                                    {"kd", "loop.loop_1.kd"},
                                    {"n", "loop.loop_1.n"},
                                    {"limit", "loop.loop_1.limit"},
                                    {"motor_tau", "loop.motor.tau"},
                                    {"motor_gain", "loop.motor.gain"}});
  SteeringGains& g = r.gains;
  g.K_ff = scalar(r.used, "K_ff");
  g.kp = scalar(r.used, "kp");
  g.ki = scalar(r.used, "ki");
  g.kd = scalar(r.used, "kd");
  g.n = scalar(r.used, "n");
  g.limit = scalar(r.used, "limit");
  g.tau = scalar(r.used, "motor_tau");
  g.K = scalar(r.used, "motor_gain");

  blocksim::Options opt;
  opt.sets = sets_of(r.used);
  const blocksim::Model m = blocksim::Model::load(diagram, opt);
  open_loop(m, r.T, r.L, r.margins, r.poles);

  // The operating point: the loop at rest on its reference; the command stays inside the limits.
  const blocksim::Result run = m.run();
  const Eigen::VectorXd c = run.column("cmd");
  r.op_command = c.size() ? c.cwiseAbs().maxCoeff() : 0.0;

  r.w = logspace(-1.0, 4.0, 50);
  const auto resp = engine::lti::freqresp(r.L.A, r.L.B, r.L.C, r.L.D, r.w);
  for (std::size_t k = 0; k < r.w.size(); ++k) {
    r.L_lin.push_back(resp[k](0, 0));
    r.L_hand.push_back(steering_loop_hand(g, r.w[k]));
    r.max_rel_diff = std::max(r.max_rel_diff, std::abs(r.L_lin[k] - r.L_hand[k]) / std::abs(r.L_hand[k]));
  }

  if (!lowpass.empty()) {
    // tau_f of the experiment's encoder chain (Fig 7.2 of wheel 1).
    const auto tf = read_params(experiment, {{"filter_tau", "loop.enc_1.tau"}});
    r.has_lowpass = true;
    r.filter_tau = tf[0].value(0, 0);
    blocksim::Options o = opt;
    o.sets.emplace_back("filter_tau", tf[0].text);
    const blocksim::Model mf = blocksim::Model::load(lowpass, o);
    open_loop(mf, r.T_f, r.L_f, r.margins_f, r.poles_f);
    const auto rf = engine::lti::freqresp(r.L_f.A, r.L_f.B, r.L_f.C, r.L_f.D, r.w);
    for (std::size_t k = 0; k < r.w.size(); ++k) {
      r.Lf_lin.push_back(rf[k](0, 0));
      r.Lf_hand.push_back(steering_loop_lowpass_hand(g, r.filter_tau, r.w[k]));
      r.max_rel_diff_f =
          std::max(r.max_rel_diff_f, std::abs(r.Lf_lin[k] - r.Lf_hand[k]) / std::abs(r.Lf_hand[k]));
    }
  }

  if (!sampled.empty()) {
    // The loop as the experiment runs it: its period, its PID's period and its low-pass.
    const auto sp = read_params(experiment, {{"period", "loop.period"},
                                             {"pid_period", "loop.loop_1.period"},
                                             {"filter_tau", "loop.enc_1.tau"}});
    r.has_sampled = true;
    r.period = sp[0].value(0, 0);
    r.pid_period = sp[1].value(0, 0);
    r.filter_tau = sp[2].value(0, 0);
    const auto enc = read_params(experiment, {{"counts_per_rev", "loop.enc_1.counts_per_rev"},
                                              {"ratio", "loop.enc_1.ratio"}});
    r.quant_step = 2.0 * std::acos(-1.0) / std::abs(enc[0].value(0, 0) * enc[1].value(0, 0));
    blocksim::Options o = opt;
    for (const auto& u : sp) o.sets.emplace_back(u.name, u.text);
    const blocksim::Model md = blocksim::Model::load(sampled, o);
    OpenLoop ol = open_loop_at(md, "loop.e.out", r.period);
    r.T_d = std::move(ol.T);
    r.L_d = std::move(ol.L);
    r.margins_d = ol.margins;
    r.poles_d = std::move(ol.poles);
    const double h = r.period, nyquist = std::acos(-1.0) / h;
    for (double w : r.w)
      if (w < nyquist) r.w_d.push_back(w);
    r.w_d.push_back(nyquist);
    const auto rd = engine::lti::freqresp(r.L_d.A, r.L_d.B, r.L_d.C, r.L_d.D, r.w_d, h);
    for (std::size_t k = 0; k < r.w_d.size(); ++k) {
      r.Ld_lin.push_back(rd[k](0, 0));
      r.Ld_hand.push_back(steering_loop_sampled_hand(g, r.filter_tau, h, r.pid_period, r.w_d[k]));
      r.Lf_on_wd.push_back(steering_loop_lowpass_hand(g, r.filter_tau, r.w_d[k]));
      r.max_rel_diff_d =
          std::max(r.max_rel_diff_d, std::abs(r.Ld_lin[k] - r.Ld_hand[k]) / std::abs(r.Ld_hand[k]));
    }
    // The phase budget at the sampled loop's gain crossover, factor by factor.
    const double w = r.margins_d.gain_crossover;
    if (std::isfinite(w)) {
      const cd s(0.0, w), z = std::polar(1.0, w * h);
      const double sh = std::sin(0.5 * w * h);
      const cd zm1(-2.0 * sh * sh, std::sin(w * h));
      const cd Ld = steering_loop_sampled_hand(g, r.filter_tau, h, r.pid_period, w);
      const double gf = -std::expm1(-h / r.filter_tau);
      const cd F = gf / (zm1 + gf), M = g.K_ff + zm1 / (h * z);
      const cd G = Ld / (F * M);
      const cd Fc = 1.0 / (r.filter_tau * s + 1.0), Mc = g.K_ff + s;
      const cd Gc = steering_loop_hand(g, w) / Mc;  // C(s) K / (s (tau s + 1))
      r.budget.w = w;
      r.budget.hold = phase_diff(G, Gc);
      r.budget.filter = phase_diff(F, Fc);
      r.budget.difference = phase_diff(M, Mc);
      r.budget.shift = std::isfinite(r.margins_f.gain_crossover)
                           ? phase_diff(steering_loop_lowpass_hand(g, r.filter_tau, r.margins_f.gain_crossover),
                                        steering_loop_lowpass_hand(g, r.filter_tau, w))
                           : std::numeric_limits<double>::quiet_NaN();
    }
  }

  if (run_experiment) {
    // Every PID output of the experiment at the controller's sample time: the limiter (and the
    // PID's own clamp at the same bounds) is reached only if one of them reaches the limit.
    const auto period = read_params(experiment, {{"period", "loop.period"}});
    r.run_step = period[0].value(0, 0);
    blocksim::Options o;
    o.logs = {{"loop.loop_1.pid.u", "u1"}, {"loop.loop_2.pid.u", "u2"}, {"loop.loop_3.pid.u", "u3"}};
    const blocksim::Model e = blocksim::Model::load(experiment, o);
    engine::SimSettings s;
    s.output_step = r.run_step;
    const blocksim::Result res = e.run(s);
    if (!res.completed()) throw std::runtime_error(experiment + ": the run did not complete");
    r.run_max_command = 0.0;
    for (const char* col : {"u1", "u2", "u3"})
      r.run_max_command = std::max(r.run_max_command, res.column(col).cwiseAbs().maxCoeff());
  }
  return r;
}

std::vector<ExperimentGains> experiment_gains(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& f : fs::directory_iterator(folder)) {
    const std::string n = f.path().filename().string();
    if (n.rfind("exp_", 0) == 0 && f.path().extension() == ".xml") files.push_back(f.path().string());
  }
  std::sort(files.begin(), files.end());
  std::vector<ExperimentGains> out;
  for (const auto& file : files) {
    const auto d = blocksim::Model::read(file);
    const engine::ParameterTable& t = *d->parameters;
    std::vector<std::string> instances;
    for (const auto& e : t.entries()) {
      const std::string& p = e.path;
      const auto dot = p.find('.');
      if (dot == std::string::npos || p.find('.', dot + 1) != std::string::npos) continue;
      if (p.substr(dot + 1) == "G3" && e.kind == engine::ParameterEntry::Kind::kParam)
        instances.push_back(p.substr(0, dot));
    }
    for (const auto& inst : instances) {
      auto text = [&](const std::string& name) {
        const engine::ParameterEntry* e = t.find(inst + "." + name);
        return e ? e->value : std::string("—");
      };
      ExperimentGains g;
      g.experiment = file;
      g.instance = inst;
      g.G1 = text("G1");
      g.G2 = text("G2");
      g.G3 = text("G3");
      g.G4 = text("G4");
      g.L = text("L");
      if (t.find(inst + ".kp") && t.find(inst + ".loop_1.kd")) {
        const auto u = read_params(file, {{"K_ff", inst + ".loop_1.K_ff"},
                                          {"kp", inst + ".loop_1.kp"},
                                          {"ki", inst + ".loop_1.ki"},
                                          {"kd", inst + ".loop_1.kd"},
                                          {"n", inst + ".loop_1.n"},
                                          {"limit", inst + ".loop_1.limit"},
                                          {"motor_tau", inst + ".motor.tau"},
                                          {"motor_gain", inst + ".motor.gain"}});
        g.steering_loop = true;
        g.steering = {scalar(u, "K_ff"), scalar(u, "kp"), scalar(u, "ki"), scalar(u, "kd"),
                      scalar(u, "n"), scalar(u, "limit"), scalar(u, "motor_tau"), scalar(u, "motor_gain")};
        const SteeringGains sg = g.steering;
        g.margins = engine::lti::margins([sg](double w) { return steering_loop_hand(sg, w); },
                                         logspace(-3.0, 6.0, 200));
        if (t.find(inst + ".enc_1.tau")) {
          const double tf = read_params(file, {{"filter_tau", inst + ".enc_1.tau"}})[0].value(0, 0);
          g.filter_tau = tf;
          g.margins_f = engine::lti::margins(
              [sg, tf](double w) { return steering_loop_lowpass_hand(sg, tf, w); }, logspace(-3.0, 6.0, 200));
          if (t.find(inst + ".period") && t.find(inst + ".loop_1.period")) {
            const auto p = read_params(file, {{"period", inst + ".period"}, {"pid_period", inst + ".loop_1.period"}});
            const double h = p[0].value(0, 0), hp = p[1].value(0, 0);
            if (h > 0.0 && (hp == 0.0 || hp == h)) {
              g.sampled = true;
              g.period = h;
              g.pid_period = hp;
              // up to the Nyquist frequency pi/h, 200 points per decade
              std::vector<double> grid = logspace(-3.0, std::log10(std::acos(-1.0) / h), 200);
              grid.back() = std::acos(-1.0) / h;
              g.margins_d = engine::lti::margins(
                  [sg, tf, h, hp](double w) { return steering_loop_sampled_hand(sg, tf, h, hp, w); }, grid);
            }
          }
        }
      }
      out.push_back(std::move(g));
    }
  }
  return out;
}

// ---- chapter-7 error dynamics ----------------------------------------------------------------------

std::vector<std::complex<double>> line_error_roots(const LineGains& g) {
  auto quad = [](double b, double c, std::vector<cd>& out) {  // mu^2 + b mu + c = 0
    const cd disc = std::sqrt(cd(b * b - 4.0 * c, 0.0));
    // the root of larger modulus first, the other from the product c (no cancellation)
    const cd r1 = (b >= 0 ? -b - disc : -b + disc) / 2.0;
    const cd r2 = r1 == 0.0 ? cd(0.0) : cd(c) / r1;
    out.push_back(r1);
    out.push_back(r2);
  };
  std::vector<cd> mu;
  quad(g.G2[0] / g.L, g.G1[0] / (g.L * g.L), mu);
  quad(g.G2[2] / g.L, g.G1[2] / (g.L * g.L), mu);
  quad(g.G4 / g.L, g.G3 / (g.L * g.L), mu);
  mu.push_back(0.0);
  std::vector<cd> out;
  for (const cd& m : mu) out.push_back(g.U * m);
  std::sort(out.begin(), out.end(), [](cd a, cd b) {
    return std::abs(a) != std::abs(b) ? std::abs(a) < std::abs(b) : a.imag() < b.imag();
  });
  return out;
}

bool ErrorDynamicsResult::pass() const {
  for (const auto* sweep : {&printed, &damped})
    for (const auto& p : *sweep)
      if (!(p.max_diff <= p.tol)) return false;
  return !printed.empty();
}

namespace {

LocusPoint linearize_line(blocksim::Model& m, const LineGains& g) {
  m.set("G3", g17(g.G3)).set("G4", g17(g.G4));
  const engine::LinearModel lm = m.linearize({"push.out"}, {"plant.l"}, 0.0);
  const Eigen::MatrixXd A(lm.A);
  LocusPoint p;
  p.G3 = g.G3;
  p.error_estimate = lm.error_estimate;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) p.numeric.push_back(es.eigenvalues()[k]);
  // Bauer-Fike: every eigenvalue of A + E lies within cond2(V) ||E||_2 of one of A; the error of
  // each entry of the linearization is at most error_estimate (plus rounding), so
  // ||E||_2 <= ||E||_F <= n max|E_ij|.
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(es.eigenvectors());
  const auto& sv = svd.singularValues();
  const double cond = sv[0] / sv[sv.size() - 1];
  const double n = static_cast<double>(A.rows());
  const double entry_err = lm.error_estimate + 64.0 * std::numeric_limits<double>::epsilon() * A.norm();
  p.cond = cond;
  p.tol = cond * n * entry_err;
  LineGains gg = g;
  p.analytic = line_error_roots(gg);
  p.max_diff = pair_roots(p.analytic, p.numeric);
  return p;
}

}  // namespace

ErrorDynamicsResult analyse_error_dynamics(const std::string& diagram, const std::string& experiment,
                                           const std::string& variant,
                                           const std::vector<double>& sweep) {
  ErrorDynamicsResult r;
  r.experiment = experiment;
  r.variant = variant;
  {
    const auto d = blocksim::Model::read(experiment);
    const engine::ParameterEntry* path = d->parameters->find("loop.path");
    if (!path || path->value != "line")
      throw std::runtime_error(experiment + ": loop.path is '" + (path ? path->value : "") +
                               "': the error-dynamics analysis is for the straight line");
  }
  r.used = read_params(experiment, {{"x0", "loop.x0"},
                                    {"l_u", "loop.l_u"},
                                    {"l_ref", "loop.l_ref"},
                                    {"alpha1", "loop.alpha1"},
                                    {"alpha2", "loop.alpha2"},
                                    {"alpha3", "loop.alpha3"},
                                    {"G1", "loop.G1"},
                                    {"G2", "loop.G2"},
                                    {"G3", "loop.G3"},
                                    {"G4", "loop.G4"},
                                    {"L", "loop.L"},
                                    {"U", "loop.U1"}});
  LineGains& g = r.gains;
  g.G1 = vec3(r.used, "G1");
  g.G2 = vec3(r.used, "G2");
  g.G3 = scalar(r.used, "G3");
  g.G4 = scalar(r.used, "G4");
  g.L = scalar(r.used, "L");
  g.U = scalar(r.used, "U");

  blocksim::Options opt;
  opt.sets = sets_of(r.used);
  blocksim::Model m = blocksim::Model::load(diagram, opt);
  std::vector<double> g3s = sweep;
  g3s.push_back(g.G3);
  std::sort(g3s.begin(), g3s.end());
  g3s.erase(std::unique(g3s.begin(), g3s.end()), g3s.end());
  for (double v : g3s) {
    LineGains x = g;
    x.G3 = v;
    r.printed.push_back(linearize_line(m, x));
  }
  if (!variant.empty()) {
    r.used_variant = read_params(variant, {{"G4", "damped.G4"}});
    r.damped_G4 = r.used_variant[0].value(0, 0);
    for (double v : g3s) {
      LineGains x = g;
      x.G3 = v;
      x.G4 = r.damped_G4;
      r.damped.push_back(linearize_line(m, x));
    }
  }
  return r;
}

}  // namespace report
