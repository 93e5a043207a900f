// Both routes of the resize kinematics against finite differences of the wheel path
// r_i(s) = L_i(R(s), E_i(s)) (SPEC 2.9 test target, Appendix A.1): no derivative formula of
// the specification enters the reference. Tolerances follow from the FD error budget below.

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <doctest/doctest.h>

#include "blocks/cobot/references.h"
#include "blocks/cobot/resize_kinematics.h"
#include "blocks/cobot/wheel_geometry.h"

namespace {

using blocks::cobot::PathPoint;
using blocks::cobot::ResizePoint;
using blocks::cobot::WheelGeometry;
using blocks::cobot::WheelKinematics;
using Eigen::Vector2d;

constexpr double kPi = std::numbers::pi;
const std::vector<double> kAlpha = {-kPi / 6.0, kPi / 2.0, 7.0 * kPi / 6.0};  // SPEC 5.1

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> out;
  for (int j = 0; j < n; ++j) {
    out.push_back(a + (b - a) * j / (n - 1));
  }
  return out;
}

// 5-point first derivative, error h^4 f^(5)/30 + O(eps |f| / h).
template <class F>
auto d1(const F& f, double s, double h) {
  using V = decltype(f(s));
  const V num = f(s - 2 * h) - 8.0 * f(s - h) + 8.0 * f(s + h) - f(s + 2 * h);
  return V(num / (12.0 * h));
}

// 5-point second derivative, error h^4 f^(6)/90 + O(eps |f| / h^2).
template <class F>
auto d2(const F& f, double s, double h) {
  using V = decltype(f(s));
  const V num = -f(s - 2 * h) + 16.0 * f(s - h) - 30.0 * f(s) + 16.0 * f(s + h) - f(s + 2 * h);
  return V(num / (12.0 * h * h));
}

// A smooth reference s -> (R, T, kappaN), s -> (E, E', E'').
struct Trajectory {
  std::string name;
  std::function<PathPoint(double)> path;
  std::function<ResizePoint(double)> resize;
  std::vector<double> s_grid;  // where to compare [m]
  double h_scale = 1.0;        // FD steps are multiplied by this (short features need small h)
};

// Forced resize with alpha_i(s) = alpha_i + 0.3 sin(0.7 s) (SPEC A.1: exercises the alpha terms).
ResizePoint forced_resize_wobble(double s, double alpha) {
  ResizePoint e = blocks::cobot::forced_resize(s, {}, {}, alpha);
  e.E(1) = alpha + 0.3 * std::sin(0.7 * s);
  e.dE(1) = 0.3 * 0.7 * std::cos(0.7 * s);
  e.ddE(1) = -0.3 * 0.7 * 0.7 * std::sin(0.7 * s);
  return e;
}

// Chapter-4 quantities from r_i(s) = L_i(R(s), E_i(s)) alone, no derivative formula of SPEC.
struct FdKinematics {
  Vector2d v, a, t, kn;
  double sigma, d2s_dsi2, kappa, u, phi_dot, phi;
};

FdKinematics fd_kinematics(const WheelGeometry& g, const Trajectory& tr, double s, double U) {
  const double h_in = 1e-3 * tr.h_scale;   // inner first derivative
  const double h_out = 2e-3 * tr.h_scale;  // outer derivative of an FD quantity
  const double h_2 = 4e-3 * tr.h_scale;    // second derivative
  const auto r = [&](double x) -> Vector2d { return g.position(tr.path(x).R, tr.resize(x).E); };
  const auto rp = [&](double x) -> Vector2d { return d1(r, x, h_in); };
  FdKinematics k;
  k.v = rp(s);
  k.a = d2(r, s, h_2);
  const double speed = k.v.norm();
  k.t = k.v / speed;
  k.sigma = 1.0 / speed;
  k.u = U * speed;
  k.phi = std::atan2(k.v(1), k.v(0));
  const auto t_of = [&](double x) -> Vector2d { return rp(x).normalized(); };
  k.kn = d1(t_of, s, h_out) / speed;  // kappa_i n_i = (dt_i/ds)/|r'|
  const auto sigma_of = [&](double x) { return 1.0 / rp(x).norm(); };
  k.d2s_dsi2 = d1(sigma_of, s, h_out) / speed;  // d2s/ds_i^2 = (dsigma_i/ds)/|r'|
  const Vector2d v0 = k.v;
  const auto angle_of = [&](double x) {  // angle of r'(x) relative to r'(s), no wrap
    const Vector2d w = rp(x);
    return std::atan2(v0(0) * w(1) - v0(1) * w(0), v0.dot(w));
  };
  const double dphi_ds = d1(angle_of, s, h_out);
  k.phi_dot = U * dphi_ds;    // phi_dot_i = U d(atan2 r')/ds
  k.kappa = dphi_ds / speed;  // signed curvature d phi/ds_i
  return k;
}

// Largest |got - want| / max(1, |want|) seen so far, per quantity.
struct MaxErr {
  double v = 0, a = 0, t = 0, sigma = 0, kn = 0, d2s = 0, kappa = 0, u = 0, phi_dot = 0, phi = 0;
  static double rel(double got, double want) {
    return std::abs(got - want) / std::max(1.0, std::abs(want));
  }
  static double rel(const Vector2d& got, const Vector2d& want) {
    return (got - want).norm() / std::max(1.0, want.norm());
  }
  void add(const WheelKinematics& k, const FdKinematics& f) {
    v = std::max(v, rel(k.v, f.v));
    a = std::max(a, rel(k.a, f.a));
    t = std::max(t, rel(k.t, f.t));
    sigma = std::max(sigma, rel(k.sigma, f.sigma));
    kn = std::max(kn, rel(k.kn, f.kn));
    d2s = std::max(d2s, rel(k.d2s_dsi2, f.d2s_dsi2));
    kappa = std::max(kappa, rel(k.kappa, f.kappa));
    u = std::max(u, rel(k.u, f.u));
    phi_dot = std::max(phi_dot, rel(k.phi_dot, f.phi_dot));
    phi = std::max(phi, std::abs(std::remainder(k.phi - f.phi, 2.0 * kPi)));
  }
};

// SPEC A.1 set: helix a = 0.464, c in {1, 2, 0.464}, forced resize, alpha_i constant or
// wobbling, wheels 1-3, 25 values of s in [0.05, 6.9]: 450 points.
std::vector<Trajectory> helix_trajectories() {
  std::vector<Trajectory> out;
  const std::vector<double> helix_s = linspace(0.05, 6.9, 25);
  for (const double c : {1.0, 2.0, 0.464}) {
    const auto path = [c](double s) { return blocks::cobot::helix_path(s, 0.464, c); };
    for (const double alpha : kAlpha) {
      std::ostringstream name;
      name << "helix c=" << c << ", forced resize, alpha=" << alpha;
      out.push_back({name.str(), path,
                     [alpha](double s) { return blocks::cobot::forced_resize(s, {}, {}, alpha); },
                     helix_s});
      out.push_back({name.str() + " + 0.3 sin(0.7 s)", path,
                     [alpha](double s) { return forced_resize_wobble(s, alpha); }, helix_s});
    }
  }
  return out;
}

// E-5.3: the line with the P-2 free-resize windows, wheels 1-3, 24 values of s in [0.03, 0.97]
// (all > 0.01 m from the window ends, where l''' jumps): 72 points. The bump has
// |l^(6)| = dl |b^(6)| / w^6 ~ 6e5 1/m^5, so the line uses FD steps 4x smaller.
std::vector<Trajectory> line_trajectories() {
  std::vector<Trajectory> out;
  const std::vector<std::optional<blocks::cobot::FreeResizeWindow>> windows = {
      blocks::cobot::FreeResizeWindow{0.1, 0.4, 0.05}, std::nullopt,
      blocks::cobot::FreeResizeWindow{0.3, 0.4, 0.05}};
  for (int i = 0; i < 3; ++i) {
    const double alpha = kAlpha[i];
    const auto window = windows[i];
    out.push_back(
        {"line, free resize, wheel " + std::to_string(i + 1),
         [](double s) { return blocks::cobot::line_path(s); },
         [alpha, window](double s) { return blocks::cobot::free_resize(s, 0.2, window, alpha); },
         linspace(0.03, 0.97, 24), 0.25});
  }
  return out;
}

// Largest allowed errors, relative to max(1, |want|), per group of quantities.
struct FdBudget {
  double first;   // v_i, t_i, sigma_i, u_i, phi_i
  double second;  // a_i
  double nested;  // kappa_i n_i, kappa_i, phi_dot_i (FD of an FD quantity)
  double d2s;     // d2s/ds_i^2 = (dsigma_i/ds)/|v_i|
};

struct FdSet {
  std::string name;
  std::vector<Trajectory> trajectories;
  FdBudget budget;
  int min_points;  // points with |v_i| >= 0.1 that must be compared
};

// Budgets. Rounding noise of r' is delta ~ eps |r| / h_in (1e-13 helix, 1e-12 line); points
// with |v_i| < 0.1 are skipped (FD rounding grows like 1/|v_i|^k there; 14 of 450 helix points).
//  helix (h_in = 1e-3, h_out = 2e-3, h_2 = 4e-3): first: h^4 |r^(5)|/30 + delta ~ 1e-12
//   -> 1e-10; a_i: eps |r| / h_2^2 ~ 1e-10 -> 1e-9; nested: delta / (h_out |v_i|^2) ~ 5e-9
//   -> 1e-8; d2s: delta / (h_out |v_i|^3) ~ 5e-8 -> 1e-7.
//  line (steps / 4): first: h_in^4 |l^(5)|/30 ~ 1.5e-11 -> 1e-10; a_i: h_2^4 |l^(6)|/90
//   ~ 6e-9 -> 2e-8; nested and d2s: delta / h_out ~ 4e-9 (|v_i| ~ 1) -> 5e-8.
std::vector<FdSet> fd_sets() {
  return {{"helix (SPEC A.1)", helix_trajectories(), {1e-10, 1e-9, 1e-8, 1e-7}, 430},
          {"line + free resize (E-5.3)", line_trajectories(), {1e-10, 2e-8, 5e-8, 5e-8}, 72}};
}

using Route = std::function<WheelKinematics(const PathPoint&, const ResizePoint&)>;

// `route` against FD of r_i(s) of geometry `g` on every FD set, U = 0.5 m/s.
void check_against_fd(const WheelGeometry& g, const Route& route) {
  constexpr double U = 0.5;
  for (const FdSet& set : fd_sets()) {
    INFO(set.name << ", " << g.name());
    MaxErr m;
    int points = 0;
    for (const Trajectory& tr : set.trajectories) {
      for (const double s : tr.s_grid) {
        const PathPoint p = tr.path(s);
        const ResizePoint e = tr.resize(s);
        if (blocks::cobot::direct_wheel_velocity(g, p, e).norm() < 0.1) {
          continue;
        }
        ++points;
        WheelKinematics k = route(p, e);
        FdKinematics f = fd_kinematics(g, tr, s, U);
        k.u /= U;  // compare u_i/U and phi_dot_i/U: U only scales them
        k.phi_dot /= U;
        f.u /= U;
        f.phi_dot /= U;
        m.add(k, f);
      }
    }
    CHECK(points >= set.min_points);
    const FdBudget& b = set.budget;
    CHECK(m.v <= b.first);
    CHECK(m.t <= b.first);
    CHECK(m.sigma <= b.first);
    CHECK(m.u <= b.first);
    CHECK(m.phi <= b.first);
    CHECK(m.a <= b.second);
    CHECK(m.kn <= b.nested);
    CHECK(m.kappa <= b.nested);
    CHECK(m.phi_dot <= b.nested);
    CHECK(m.d2s <= b.d2s);
  }
}

}  // namespace

TEST_CASE("chapter4_route(PrototypeGeometry) matches FD of r_i(s) (SPEC A.1, E-5.3)") {
  const blocks::cobot::PrototypeGeometry g;
  check_against_fd(g, [&](const PathPoint& p, const ResizePoint& e) {
    return blocks::cobot::chapter4_route(g, p, e, 0.5);
  });
}

TEST_CASE("closed_form S-41..S-49 matches FD of r_i(s) (SPEC A.1, E-5.3)") {
  const blocks::cobot::PrototypeGeometry g;
  check_against_fd(g, [](const PathPoint& p, const ResizePoint& e) {
    return blocks::cobot::closed_form(p, e, 0.5);
  });
}

TEST_CASE("chapter4_route(OffsetGeometry d = 0.03) matches FD of its own r_i(s)") {
  const blocks::cobot::OffsetGeometry g(0.03);
  check_against_fd(g, [&](const PathPoint& p, const ResizePoint& e) {
    return blocks::cobot::chapter4_route(g, p, e, 0.5);
  });
}

TEST_CASE("Both routes match FD of r_i(s) with l_u = 0.8 m/rad (theta = R_3 / l_u)") {
  const blocks::cobot::PrototypeGeometry g(0.8);
  check_against_fd(g, [&](const PathPoint& p, const ResizePoint& e) {
    return blocks::cobot::chapter4_route(g, p, e, 0.5);
  });
  check_against_fd(g, [](const PathPoint& p, const ResizePoint& e) {
    return blocks::cobot::closed_form(p, e, 0.5, 0.8);
  });
}

TEST_CASE("closed_form_offset (d = 0.03) matches FD of the offset r_i(s)") {
  const blocks::cobot::OffsetGeometry g(0.03);
  check_against_fd(g, [](const PathPoint& p, const ResizePoint& e) {
    return blocks::cobot::closed_form_offset(p, e, 0.5, 0.03);
  });
}
