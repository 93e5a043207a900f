// The cobot animation (anim/cobot_scene.h).
#include "anim/cobot_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "blocks/cobot/wheel_geometry.h"

namespace anim {

namespace {

const char* const kWheelColor[3] = {"#1f77b4", "#d62728", "#2ca02c"};
constexpr double kMargin = 0.1;          // m around everything drawn

Eigen::Vector3d lift(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

std::string label_text(double t, std::optional<double> s) {
  char buf[96];
  if (s)
    std::snprintf(buf, sizeof buf, "t = %.2f s   s = %.3f m", t, *s);
  else
    std::snprintf(buf, sizeof buf, "t = %.2f s", t);
  return buf;
}

// Every `step`-th point of rows [from, to) of (x, y), plus the last one.
std::vector<Eigen::Vector3d> row_path(const engine::Log& log, const Value& x, const Value& y,
                                      long long from, long long to) {
  std::vector<Eigen::Vector3d> out;
  if (to <= from) return out;
  const long long n = to - from;
  const long long step = std::max<long long>(1, n / static_cast<long long>(kMaxPathPoints));
  for (long long r = from; r < to; r += step) out.emplace_back(x.at(log, r), y.at(log, r), 0.0);
  if ((n - 1) % step != 0) out.emplace_back(x.at(log, to - 1), y.at(log, to - 1), 0.0);
  return out;
}

}  // namespace

Eigen::Vector2d wheel_contact(double X, double Y, double theta, double l, double alpha,
                              double l_u) {
  const blocks::cobot::PrototypeGeometry g(l_u);
  return g.position(Eigen::Vector3d(X, Y, l_u * theta), Eigen::Vector2d(l, alpha));
}

std::array<Eigen::Vector2d, 3> wheel_contacts(const CobotInputs& in, const Sampler& at) {
  std::array<Eigen::Vector2d, 3> r;
  for (int i = 0; i < 3; ++i)
    r[i] = wheel_contact(at(in.X), at(in.Y), at(in.theta), at(in.l[i]), at(in.alpha[i]), in.l_u);
  return r;
}

Animation cobot_animation(const ResolvedAnimation& a, const engine::Log& log) {
  if (!a.cobot) throw std::invalid_argument("animation '" + a.spec.id + "' is not a cobot animation");
  if (log.rows() == 0 || !log.kept())
    throw std::invalid_argument("animation '" + a.spec.id + "': the run has no rows in memory");
  const CobotInputs& in = *a.cobot;
  const long long rows = log.rows();
  const double t0 = log.at(0, 0), t1 = log.at(rows - 1, 0);

  Animation out;
  out.id = a.spec.id;
  out.kind = "cobot";
  out.fps = a.spec.fps;
  out.speed = a.spec.speed;
  out.width = a.spec.width;
  out.height = a.spec.height;
  out.view.kind = ViewKind::kTop;
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);

  Polyline reference;
  if (in.reference) {
    reference.points = row_path(log, in.X_ref, in.Y_ref, 0, rows);
    reference.color = "#888888";
    reference.width = 1.5;
    reference.dashed = true;
    reference.role = "reference";
    for (const auto& p : reference.points) grow_bounds(lo, hi, p);
  }

  Sampler at(log);
  for (double t : frame_times(t0, t1, a.spec.fps, a.spec.speed)) {
    at.seek(t);
    Frame f;
    f.t = t;
    const Eigen::Vector3d c(at(in.X), at(in.Y), 0.0);
    const auto r = wheel_contacts(in, at);
    if (in.reference) {
      f.lines.push_back(reference);
      Polyline ghost;
      for (int i = 0; i < 3; ++i)
        ghost.points.push_back(lift(wheel_contact(at(in.X_ref), at(in.Y_ref), at(in.theta_ref),
                                                  at(in.l_ref[i]), at(in.alpha[i]), in.l_u)));
      ghost.color = "#9e9e9e";
      ghost.width = 1.5;
      ghost.closed = true;
      ghost.dashed = true;
      ghost.role = "ghost";
      for (const auto& p : ghost.points) grow_bounds(lo, hi, p);
      f.lines.push_back(std::move(ghost));
    }
    // The centre's path: the rows inside the trail window, then the current point.
    const double from_t = a.spec.trail ? t - *a.spec.trail : t0;
    long long first = 0;
    while (first < rows && log.at(first, 0) < from_t) ++first;
    long long last = first;
    while (last < rows && log.at(last, 0) <= t) ++last;
    Polyline path;
    path.points = row_path(log, in.X, in.Y, first, last);
    path.points.push_back(c);
    path.color = "#000000";
    path.width = 2.5;
    path.role = "path";
    f.lines.push_back(std::move(path));

    Polyline body;
    for (const auto& p : r) body.points.push_back(lift(p));
    body.color = "#404040";
    body.width = 2.5;
    body.closed = true;
    body.role = "body";
    f.lines.push_back(std::move(body));
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      Polyline module;
      module.points = {c, lift(r[i])};
      module.color = "#a0a0a0";
      module.width = 1.0;
      module.role = "module_" + n;
      f.lines.push_back(std::move(module));
      const double phi = at(in.phi[i]);
      const Eigen::Vector3d half(0.5 * kWheelLength * std::cos(phi),
                                 0.5 * kWheelLength * std::sin(phi), 0.0);
      Polyline wheel;
      wheel.points = {lift(r[i]) - half, lift(r[i]) + half};
      wheel.color = kWheelColor[i];
      wheel.width = 5.0;
      wheel.role = "wheel_" + n;
      f.lines.push_back(std::move(wheel));
      f.markers.push_back({lift(r[i]), kWheelColor[i], 3.0, "contact_" + n});
      grow_bounds(lo, hi, lift(r[i]) - half);
      grow_bounds(lo, hi, lift(r[i]) + half);
    }
    f.markers.push_back({c, "#000000", 4.0, "centre"});
    grow_bounds(lo, hi, c);
    f.labels.push_back({label_text(t, in.s ? std::optional<double>(at(*in.s)) : std::nullopt),
                        "top-left"});
    out.frames.push_back(std::move(f));
  }
  if (!lo.allFinite() || !hi.allFinite()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d m(kMargin, kMargin, 0.0);
  out.view.lo = lo - m;
  out.view.hi = hi + m;
  out.view.lo.z() = out.view.hi.z() = 0.0;
  return out;
}

}  // namespace anim
