#include "tests/diagrams/chapter7_runs.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <doctest/doctest.h>

namespace tests::chapter7 {

namespace {

Run run_exp(const std::string& file, const engine::SimSettings& overrides = {}) {
  return tests::run_file("diagrams/cobot/" + file, overrides);
}

// A variant of an experiment file, loaded as if it were diagrams/cobot/<name> (so that its
// file="closed_loop_7_3.xml" resolves); the file itself is never written.
Run run_variant(const std::string& file, const std::string& name,
                const std::vector<std::pair<std::string, std::string>>& edits) {
  return tests::run_text(variant_text(file, edits), {}, {},
                         tests::source_path("diagrams/cobot/" + name));
}

}  // namespace

std::string variant_text(const std::string& file,
                         const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::string path = tests::source_path("diagrams/cobot/" + file);
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  // Drop the <figure ...> ... </figure> elements (not needed to run),
  for (std::size_t at = xml.find("<figure"); at != std::string::npos; at = xml.find("<figure")) {
    const std::size_t end = xml.find("</figure>", at);
    if (end == std::string::npos)
      throw std::runtime_error(file + ": unterminated <figure>");
    xml.erase(at, end + std::string("</figure>").size() - at);
  }
  // And the <animation .../> elements.
  for (std::size_t at = xml.find("<animation"); at != std::string::npos; at = xml.find("<animation")) {
    const std::size_t end = xml.find("/>", at);
    if (end == std::string::npos)
      throw std::runtime_error(file + ": unterminated <animation>");
    xml.erase(at, end + 2 - at);
  }
  for (const auto& [from, to] : edits) {
    const std::size_t at = xml.find(from);
    if (at == std::string::npos || xml.find(from, at + 1) != std::string::npos)
      throw std::runtime_error(file + ": '" + from + "' must occur exactly once");
    xml.replace(at, from.size(), to);
  }
  return xml;
}

const Run& line_run() {
  static const Run r = run_exp("exp_7_3_line.xml");
  return r;
}
const Run& helix_c1_run() {
  static const Run r = run_exp("exp_7_3_helix.xml");
  return r;
}
const Run& helix_c0464_run() {
  static const Run r = run_exp("exp_7_3_helix_c0464.xml");
  return r;
}
const Run& line_long_run() {
  static const Run r =
      run_variant("exp_7_3_line.xml", "exp_7_3_line_10s.xml", {{"t_end=\"4\"", "t_end=\"10\""}});
  return r;
}
const Run& line_long_g3_minus_run() {
  static const Run r = run_variant("exp_7_3_line.xml", "exp_7_3_line_10s_g3_minus.xml",
                                   {{"t_end=\"4\"", "t_end=\"10\""}, {"G3=\"10\"", "G3=\"-10\""}});
  return r;
}
const Run& damping_run() {
  static const Run r = run_exp("exp_7_3_line_resize_damping.xml");
  return r;
}
const Run& steering_loop_run() {
  static const Run r = run_exp("exp_7_3_line_steering_loop.xml");
  return r;
}
const Run& line_fine_cvode_run() {
  static const Run r = [] {
    engine::SimSettings s;
    s.output_step = kFineRowDt;
    return run_exp("exp_7_3_line.xml", s);
  }();
  return r;
}
const Run& line_fine_rk4_run() {
  static const Run r = [] {
    engine::SimSettings s;
    s.solver = "rk4";
    s.step = kRk4Step;
    s.output_step = kFineRowDt;
    return run_exp("exp_7_3_line.xml", s);
  }();
  return r;
}

PathPoint helix(double s, double c) {
  const double a = kA, k = std::hypot(a, c), p = s / k;
  return {Eigen::Vector3d(a * std::cos(p), a * std::sin(p), c * p),
          Eigen::Vector3d(-(a / k) * std::sin(p), (a / k) * std::cos(p), c / k),
          Eigen::Vector3d(-(a / k / k) * std::cos(p), -(a / k / k) * std::sin(p), 0.0)};
}

double helix_body_angle(int i, double s, double c, double l) {
  const PathPoint h = helix(s, c);
  const double k = std::hypot(kA, c);
  const double theta = c * s / k, dtheta = c / k;
  const double psi = theta + kAlpha[i];
  const double vx = h.T[0] - l * dtheta * std::sin(psi);
  const double vy = h.T[1] + l * dtheta * std::cos(psi);
  return wrap(std::atan2(vy, vx) - theta);
}

void require_completed(const std::string& name, const Run& r) {
  INFO(name);
  if (!r.result.completed && r.result.error) {
    INFO("run failed: " << r.result.error->what());
    REQUIRE(r.result.completed);
  }
  REQUIRE(r.result.completed);
}

int row_at(const Run& r, double t) {
  const Eigen::VectorXd times = r.col("t");
  for (Eigen::Index k = 0; k < times.size(); ++k)
    if (std::abs(times[k] - t) < 1e-9)
      return static_cast<int>(k);
  INFO("no row at t = " << t);
  REQUIRE(false);
  return -1;
}

double interpolate(const Eigen::VectorXd& x, const Eigen::VectorXd& y, double x0) {
  for (Eigen::Index k = 0; k + 1 < x.size(); ++k) {
    if (x[k] <= x0 && x0 <= x[k + 1]) {
      if (x[k + 1] == x[k])
        return y[k];
      const double w = (x0 - x[k]) / (x[k + 1] - x[k]);
      return (1.0 - w) * y[k] + w * y[k + 1];
    }
  }
  INFO("x0 = " << x0 << " outside [" << x[0] << ", " << x[x.size() - 1] << "]");
  REQUIRE(false);
  return 0.0;
}

int settles_below(const Eigen::VectorXd& e, double threshold) {
  int last_above = -1;
  for (Eigen::Index k = 0; k < e.size(); ++k)
    if (!(std::abs(e[k]) < threshold))
      last_above = static_cast<int>(k);
  if (last_above == static_cast<int>(e.size()) - 1)
    return -1;
  return last_above + 1;
}

Eigen::VectorXd distance3(const Eigen::VectorXd& a1, const Eigen::VectorXd& a2,
                          const Eigen::VectorXd& a3, const Eigen::VectorXd& b1,
                          const Eigen::VectorXd& b2, const Eigen::VectorXd& b3) {
  Eigen::VectorXd d(a1.size());
  for (Eigen::Index k = 0; k < a1.size(); ++k)
    d[k] = std::sqrt((a1[k] - b1[k]) * (a1[k] - b1[k]) + (a2[k] - b2[k]) * (a2[k] - b2[k]) +
                     (a3[k] - b3[k]) * (a3[k] - b3[k]));
  return d;
}

}  // namespace tests::chapter7
