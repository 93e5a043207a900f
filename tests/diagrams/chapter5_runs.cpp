#include "tests/diagrams/chapter5_runs.h"

#include <algorithm>
#include <sstream>
#include <vector>

#include <doctest/doctest.h>

namespace tests::chapter5 {

namespace {

Run run_exp(const std::string& file, const engine::SimSettings& overrides = {}) {
  return tests::run_file("diagrams/cobot/" + file, overrides);
}

}  // namespace

const Run& line_run() {
  static const Run r = run_exp("exp_5_3_line_free_resize.xml");
  return r;
}
const Run& helix_c1_run() {
  static const Run r = run_exp("exp_5_4_1_helix_fixed_c1.xml");
  return r;
}
const Run& helix_c2_run() {
  static const Run r = run_exp("exp_5_4_1_helix_fixed_c2.xml");
  return r;
}
const Run& forced_run() {
  static const Run r = run_exp("exp_5_4_2_helix_forced_resize.xml");
  return r;
}
const Run& free_run() {
  static const Run r = run_exp("exp_5_4_3_helix_free_resize.xml");
  return r;
}

engine::SimSettings cvode_settings() {
  engine::SimSettings s;
  s.solver = "cvode-bdf";
  s.rtol = 1e-10;
  s.atol = 1e-12;
  return s;
}
const Run& line_cvode_run() {
  static const Run r = run_exp("exp_5_3_line_free_resize.xml", cvode_settings());
  return r;
}
const Run& free_cvode_run() {
  static const Run r = run_exp("exp_5_4_3_helix_free_resize.xml", cvode_settings());
  return r;
}

double bump(double x) {
  return (x > 0.0 && x < 1.0) ? 64.0 * x * x * x * (1 - x) * (1 - x) * (1 - x) : 0.0;
}
double bump_d1(double x) {
  return (x > 0.0 && x < 1.0) ? 192.0 * x * x * (1 - x) * (1 - x) * (1 - 2 * x) : 0.0;
}
double bump_d2(double x) {
  return (x > 0.0 && x < 1.0) ? 384.0 * x * (1 - x) * (1 - 5 * x + 5 * x * x) : 0.0;
}

Crank crank(double beta) {
  const double d_r = 0.1475, d_c = 0.125, k = d_c / d_r;  // SPEC 2.2
  const double sb = std::sin(beta), cb = std::cos(beta);
  const double D = std::sqrt(1.0 - k * k * sb * sb);
  Crank c;
  c.l = d_r * D + d_c * cb;                // S-5
  c.l_b = -d_c * sb * (1.0 + k * cb / D);  // S-6
  // S-7
  c.l_bb =
      -d_c * cb - d_c * k * (std::cos(2.0 * beta) / D + k * k * sb * sb * cb * cb / (D * D * D));
  return c;
}

Validation validate(const Run& r) {
  Validation v;
  const Eigen::VectorXd t = r.col("t");
  for (int i = 1; i <= 3; ++i) {
    const Eigen::VectorXd dx = wcol(r, "x", i) - wcol(r, "x", i, "_ref");
    const Eigen::VectorXd dy = wcol(r, "y", i) - wcol(r, "y", i, "_ref");
    const Eigen::VectorXd dphi = wcol(r, "phi", i) - wcol(r, "phi", i, "_ref");
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      const double dr = std::hypot(dx[k], dy[k]);
      // !(a <= b) also catches NaN
      if (!(dr <= v.max_position)) {
        v.max_position = dr;
        v.position_wheel = i;
        v.position_t = t[k];
      }
      if (!(std::abs(dphi[k]) <= v.max_angle)) {
        v.max_angle = std::abs(dphi[k]);
        v.angle_wheel = i;
        v.angle_t = t[k];
      }
    }
  }
  return v;
}

std::string describe(const std::string& name, const Validation& v) {
  std::ostringstream os;
  os.precision(3);
  os << name << ": max |r_i,s - r_i,r| = " << v.max_position << " m (wheel " << v.position_wheel
     << ", t = " << v.position_t << " s), max |phi_i - unwrap(atan2)| = " << v.max_angle
     << " rad (wheel " << v.angle_wheel << ", t = " << v.angle_t << " s)";
  return os.str();
}

Validation check_experiment(const std::string& name, const Run& r, double t_end, double tol) {
  INFO(name);
  if (!r.result.completed && r.result.error) {
    INFO("run failed: " << r.result.error->what());
  }
  REQUIRE(r.result.completed);

  // Logged-column contract of the chapter-5 experiments (comment in each exp_5_*.xml).
  std::vector<std::string> contract = {"t", "s", "X", "Y", "theta"};
  for (int i = 1; i <= 3; ++i) {
    for (const char* stem : {"phi", "phidot", "u", "x", "y", "l"}) {
      contract.push_back(stem + std::to_string(i));
    }
    for (const char* stem : {"phi", "x", "y"}) {
      contract.push_back(stem + std::to_string(i) + "_ref");
    }
  }
  for (const auto& c : contract) {
    INFO("logged column " << c);
    CHECK(r.result.log.find(c) >= 0);
  }

  // Run length (SPEC C.1): rows at k * 0.01 s up to the last one not after t_end.
  const Eigen::VectorXd t = r.col("t");
  REQUIRE(t.size() >= 2);
  const Eigen::VectorXd k = Eigen::VectorXd::LinSpaced(t.size(), 0.0, t.size() - 1.0);
  CHECK_NEAR(t, Eigen::VectorXd(kRowDt * k), tests::kRoundoff);
  const double t_last = t[t.size() - 1];
  {
    std::ostringstream os;
    os.precision(12);
    os << "t_end " << t_end << " s, last row t = " << t_last << " s";
    INFO(os.str());
    CHECK(t_last <= t_end);
    CHECK(t_end < t_last + kRowDt);
  }
  CHECK_NEAR(r.result.settings.t_end, t_end, tests::kRoundoff);

  // The dissertation's check (Fig 5.1 comparison, SPEC 3.6 / 4.6 / A.4).
  const Validation v = validate(r);
  MESSAGE(describe(name, v));
  CHECK(v.max_position < tol);
  CHECK(v.max_angle < tol);
  return v;
}

Extrapolated extrapolate(const Eigen::VectorXd& t, const Eigen::VectorXd& f,
                         const Eigen::VectorXd& fdot, double t_target) {
  const Eigen::Index n = t.size();
  const double h = t[n - 1] - t[n - 2], dt = t_target - t[n - 1];
  const double K = 2.0 * std::abs(f[n - 1] - 2.0 * f[n - 2] + f[n - 3]) / (h * h);
  return {f[n - 1] + fdot[n - 1] * dt, 0.5 * K * dt * dt};
}

namespace {

Extremum extremum(const Eigen::VectorXd& f, int first, int last, bool want_max) {
  const int n = static_cast<int>(f.size());
  if (last < 0 || last >= n)
    last = n - 1;
  Extremum e;
  for (int k = first; k <= last; ++k) {
    if (e.row < 0 || (want_max ? f[k] > e.value : f[k] < e.value)) {
      e.value = f[k];
      e.row = k;
    }
  }
  double d2 = 0.0;
  for (int k = std::max(1, e.row - 2); k <= std::min(n - 2, e.row + 2); ++k) {
    d2 = std::max(d2, std::abs(f[k + 1] - 2.0 * f[k] + f[k - 1]));
  }
  e.sampling_error = 2.0 * d2 / 8.0;
  return e;
}

std::string extremum_message(const std::string& what, const char* kind, const Extremum& m,
                             double printed, double half) {
  std::ostringstream os;
  os.precision(10);
  os << what << ": sampled " << kind << " " << m.value << " (row " << m.row << "), SPEC " << printed
     << " +- " << half << ", sampling error <= " << m.sampling_error;
  return os.str();
}

}  // namespace

Extremum sampled_max(const Eigen::VectorXd& f, int first, int last) {
  return extremum(f, first, last, true);
}
Extremum sampled_min(const Eigen::VectorXd& f, int first, int last) {
  return extremum(f, first, last, false);
}

void check_printed_max(const std::string& what, const Extremum& m, double printed, double half) {
  INFO(extremum_message(what, "max", m, printed, half));
  CHECK(m.value <= printed + half);
  CHECK(m.value >= printed - half - m.sampling_error);
}

void check_printed_min(const std::string& what, const Extremum& m, double printed, double half) {
  INFO(extremum_message(what, "min", m, printed, half));
  CHECK(m.value >= printed - half);
  CHECK(m.value <= printed + half + m.sampling_error);
}

}  // namespace tests::chapter5
