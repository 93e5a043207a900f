// The arm animation (anim/arm_scene.h).
#include "anim/arm_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace anim {

namespace {

constexpr double kAxisLength = 0.3;  // m, base frame axes
constexpr double kGridStep = 0.5;    // m

Eigen::VectorXd joints_at(const ArmInputs& in, const Sampler& at) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(in.q.size()));
  for (std::size_t j = 0; j < in.q.size(); ++j) q[static_cast<Eigen::Index>(j)] = at(in.q[j]);
  return q;
}

Eigen::VectorXd joints_of_row(const ArmInputs& in, const engine::Log& log, long long row) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(in.q.size()));
  for (std::size_t j = 0; j < in.q.size(); ++j)
    q[static_cast<Eigen::Index>(j)] = in.q[j].at(log, row);
  return q;
}

std::vector<Eigen::Vector3d> decimate(const std::vector<Eigen::Vector3d>& p, std::size_t from,
                                      std::size_t to) {
  std::vector<Eigen::Vector3d> out;
  if (to <= from) return out;
  const std::size_t n = to - from;
  const std::size_t step = std::max<std::size_t>(1, n / kMaxPathPoints);
  for (std::size_t i = from; i < to; i += step) out.push_back(p[i]);
  if ((n - 1) % step != 0) out.push_back(p[to - 1]);
  return out;
}

}  // namespace

std::vector<Eigen::Vector3d> joint_positions(const blocks::arm::DhTable& table,
                                             const Eigen::VectorXd& q) {
  const std::size_t n = table.size();
  std::vector<double> frames(16 * n);
  blocks::arm::forward(table, q, frames.data());
  std::vector<Eigen::Vector3d> out;
  out.reserve(n + 1);
  out.emplace_back(0.0, 0.0, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Matrix4d> T(frames.data() + 16 * i);
    out.emplace_back(T.block<3, 1>(0, 3));
  }
  return out;
}

Animation arm_animation(const ResolvedAnimation& a, const engine::Log& log) {
  if (!a.arm) throw std::invalid_argument("animation '" + a.spec.id + "' is not an arm animation");
  if (log.rows() == 0 || !log.kept())
    throw std::invalid_argument("animation '" + a.spec.id + "': the run has no rows in memory");
  const ArmInputs& in = *a.arm;
  const long long rows = log.rows();
  const double t0 = log.at(0, 0), t1 = log.at(rows - 1, 0);

  Animation out;
  out.id = a.spec.id;
  out.kind = "arm";
  out.fps = a.spec.fps;
  out.speed = a.spec.speed;
  out.width = a.spec.width;
  out.height = a.spec.height;
  out.view.kind = ViewKind::kPerspective;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // the base

  // The TCP at every row (the trail), the planned path.
  std::vector<Eigen::Vector3d> tcp_rows;
  tcp_rows.reserve(static_cast<std::size_t>(rows));
  for (long long r = 0; r < rows; ++r) {
    tcp_rows.push_back(joint_positions(in.table, joints_of_row(in, log, r)).back());
    grow_bounds(lo, hi, tcp_rows.back());
  }
  Polyline planned;
  if (in.planned) {
    std::vector<Eigen::Vector3d> pts;
    for (long long r = 0; r < rows; ++r)
      pts.emplace_back((*in.planned)[0].at(log, r), (*in.planned)[1].at(log, r),
                       (*in.planned)[2].at(log, r));
    planned.points = decimate(pts, 0, pts.size());
    planned.color = "#d62728";
    planned.width = 1.5;
    planned.dashed = true;
    planned.role = "planned";
    for (const auto& p : planned.points) grow_bounds(lo, hi, p);
  }

  Sampler at(log);
  const std::vector<double> times = frame_times(t0, t1, a.spec.fps, a.spec.speed);
  std::vector<std::vector<Eigen::Vector3d>> poses;
  poses.reserve(times.size());
  for (double t : times) {
    at.seek(t);
    poses.push_back(joint_positions(in.table, joints_at(in, at)));
    for (const auto& p : poses.back()) grow_bounds(lo, hi, p);
  }

  // The floor grid over the bounds so far (base included), on kGridStep lines.
  const double gx0 = std::floor(lo.x() / kGridStep) * kGridStep - kGridStep;
  const double gx1 = std::ceil(hi.x() / kGridStep) * kGridStep + kGridStep;
  const double gy0 = std::floor(lo.y() / kGridStep) * kGridStep - kGridStep;
  const double gy1 = std::ceil(hi.y() / kGridStep) * kGridStep + kGridStep;
  std::vector<Polyline> grid;
  for (double x = gx0; x <= gx1 + 1e-9; x += kGridStep)
    grid.push_back({{Eigen::Vector3d(x, gy0, 0.0), Eigen::Vector3d(x, gy1, 0.0)}, "#d0d0d0", 1.0,
                     false, false, "grid"});
  for (double y = gy0; y <= gy1 + 1e-9; y += kGridStep)
    grid.push_back({{Eigen::Vector3d(gx0, y, 0.0), Eigen::Vector3d(gx1, y, 0.0)}, "#d0d0d0", 1.0,
                     false, false, "grid"});
  grow_bounds(lo, hi, Eigen::Vector3d(gx0, gy0, 0.0));
  grow_bounds(lo, hi, Eigen::Vector3d(gx1, gy1, 0.0));
  const std::vector<Polyline> axes = {
      {{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(kAxisLength, 0.0, 0.0)}, "#e41a1c", 3.0, false, false, "base_x"},
      {{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, kAxisLength, 0.0)}, "#4daf4a", 3.0, false, false, "base_y"},
      {{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, kAxisLength)}, "#377eb8", 3.0, false, false, "base_z"}};

  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    const auto& jp = poses[k];
    Frame f;
    f.t = t;
    f.lines = grid;
    f.lines.insert(f.lines.end(), axes.begin(), axes.end());
    if (in.planned) f.lines.push_back(planned);
    const double from_t = a.spec.trail ? t - *a.spec.trail : t0;
    std::size_t first = 0;
    while (first < tcp_rows.size() && log.at(static_cast<long long>(first), 0) < from_t) ++first;
    std::size_t last = first;
    while (last < tcp_rows.size() && log.at(static_cast<long long>(last), 0) <= t) ++last;
    Polyline trail;
    trail.points = decimate(tcp_rows, first, last);
    trail.points.push_back(jp.back());
    trail.color = "#ff7f0e";
    trail.width = 2.0;
    trail.role = "trail";
    f.lines.push_back(std::move(trail));
    for (std::size_t i = 1; i < jp.size(); ++i) {
      const std::string n = std::to_string(i);
      f.lines.push_back({{jp[i - 1], jp[i]}, "#505050", 6.0, false, false, "link_" + n});
      f.markers.push_back({jp[i - 1], "#1f77b4", 5.0, "joint_" + n});
    }
    f.markers.push_back({jp.back(), "#ff7f0e", 5.0, "tcp"});
    char buf[48];
    std::snprintf(buf, sizeof buf, "t = %.2f s", t);
    f.labels.push_back({buf, "top-left"});
    out.frames.push_back(std::move(f));
  }
  out.view.lo = lo;
  out.view.hi = hi;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = std::max(1.0, (hi - lo).norm());
  out.view.target = centre;
  out.view.eye = centre + extent * Eigen::Vector3d(0.9, -1.1, 0.7);
  return out;
}

}  // namespace anim
