// The arm animation (anim/arm_scene.h).
#include "anim/arm_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "anim/frame_fill.h"

namespace anim {

namespace {

constexpr double kAxisLength = 0.3;  // m, base frame axes
constexpr double kGridStep = 0.5;    // m
const char* const kCuboidBefore = "#777777";
const char* const kCuboidAfter = "#d62728";

void joints_at(const ArmInputs& in, const Sampler& at, Eigen::VectorXd& q) {
  for (std::size_t j = 0; j < in.q.size(); ++j) q[static_cast<Eigen::Index>(j)] = at(in.q[j]);
}

void joints_of_row(const ArmInputs& in, const engine::Log& log, long long row, Eigen::VectorXd& q) {
  for (std::size_t j = 0; j < in.q.size(); ++j)
    q[static_cast<Eigen::Index>(j)] = in.q[j].at(log, row);
}

// joint_positions into buffers that keep their memory from call to call.
void joint_positions_into(const blocks::arm::DhTable& table, const Eigen::VectorXd& q,
                          std::vector<double>& frames, std::vector<Eigen::Vector3d>& out) {
  const std::size_t n = table.size();
  frames.resize(16 * n);
  if (n) blocks::arm::forward(table, q, frames.data());
  out.resize(n + 1);
  out[0].setZero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Matrix4d> T(frames.data() + 16 * i);
    out[i + 1] = T.block<3, 1>(0, 3);
  }
}

// A cuboid's six polylines (two faces, four edges) through `emit(role, color, dashed)`, which
// returns the Polyline to fill.
template <class Emit>
void cuboid_lines(const std::array<Eigen::Vector3d, 8>& p, bool after, Emit&& emit) {
  const char* role = after ? "cuboid_after" : "cuboid_before";
  const char* color = after ? kCuboidAfter : kCuboidBefore;
  for (int face = 0; face < 2; ++face) {
    Polyline& l = emit(role, color, !after);
    l.closed = true;
    for (int i = 0; i < 4; ++i) l.points.push_back(p[4 * face + i]);
  }
  for (int i = 0; i < 4; ++i) {
    Polyline& l = emit(role, color, !after);
    l.points.push_back(p[i]);
    l.points.push_back(p[i + 4]);
  }
}

// True when every column of `v` holds the same value in every row.
bool same_in_every_row(const std::vector<Value>& v, const engine::Log& log) {
  for (const Value& x : v) {
    if (x.column < 0) continue;
    const double first = log.at(0, x.column);
    for (long long r = 1; r < log.rows(); ++r)
      if (!(log.at(r, x.column) == first)) return false;
  }
  return true;
}

// The frames of one arm animation, each made when asked from the log.
class ArmFrames final : public FrameSource {
 public:
  ArmFrames(const ResolvedAnimation& a, const engine::Log& log, std::size_t frames, double t0,
            std::vector<double> trail_times, bool moving_before, bool moving_after)
      : in_(*a.arm), at_(log), frames_(frames), t0_(t0), step_(a.spec.speed / a.spec.fps),
        trail_(a.spec.trail), trail_times_(std::move(trail_times)),
        moving_before_(moving_before), moving_after_(moving_after),
        q_(static_cast<Eigen::Index>(in_.q.size())) {
    for (std::size_t i = 1; i <= in_.table.size(); ++i) {
      link_role_.push_back("link_" + std::to_string(i));
      joint_role_.push_back("joint_" + std::to_string(i));
    }
  }

  std::size_t size() const override { return frames_; }

  void frame(std::size_t k, Frame& f) override {
    const double t = time_of(k);
    at_.seek(t);
    FrameFill fill(f, t);
    const auto emit = [&](const char* role, const char* color, bool dashed) -> Polyline& {
      Polyline& l = fill.line(role, color, 2.0);
      l.dashed = dashed;
      return l;
    };
    if (moving_before_) cuboid_lines(cuboid_corners(*in_.cuboid, at_), false, emit);
    if (moving_after_) cuboid_lines(cuboid_corners(*in_.cuboid_after, at_), true, emit);
    if (has_arm()) {
      const auto& jp = pose();
      const double from_t = trail_ ? t - *trail_ : t0_;
      const auto first = std::lower_bound(trail_times_.begin(), trail_times_.end(), from_t);
      const auto last = std::upper_bound(first, trail_times_.end(), t);
      fill.reveal(0, static_cast<std::size_t>(first - trail_times_.begin()),
                  static_cast<std::size_t>(last - first), jp.back());
      for (std::size_t i = 1; i < jp.size(); ++i) {
        Polyline& link = fill.line(link_role_[i - 1], "#505050", 6.0);
        link.points.push_back(jp[i - 1]);
        link.points.push_back(jp[i]);
        fill.marker(joint_role_[i - 1], "#1f77b4", 5.0, jp[i - 1]);
      }
      fill.marker("tcp", "#ff7f0e", 5.0, jp.back());
    }
    char buf[48];
    std::snprintf(buf, sizeof buf, "t = %.2f s", t);
    fill.label(buf, "top-left");
  }

  bool has_arm() const { return !in_.table.empty(); }
  double time_of(std::size_t k) const { return t0_ + static_cast<double>(k) * step_; }
  Sampler& sampler() { return at_; }
  /// The joint positions at the sampler's time (a buffer reused by the next call).
  const std::vector<Eigen::Vector3d>& pose() {
    joints_at(in_, at_, q_);
    joint_positions_into(in_.table, q_, fk_, jp_);
    return jp_;
  }

 private:
  const ArmInputs in_;
  Sampler at_;
  std::size_t frames_;
  double t0_, step_;
  std::optional<double> trail_;
  std::vector<double> trail_times_;
  bool moving_before_, moving_after_;
  Eigen::VectorXd q_;
  std::vector<double> fk_;
  std::vector<Eigen::Vector3d> jp_;
  std::vector<std::string> link_role_, joint_role_;
};

}  // namespace

std::vector<Eigen::Vector3d> joint_positions(const blocks::arm::DhTable& table,
                                             const Eigen::VectorXd& q) {
  std::vector<double> frames;
  std::vector<Eigen::Vector3d> out;
  joint_positions_into(table, q, frames, out);
  return out;
}

std::array<Eigen::Vector3d, 8> cuboid_corners(const std::vector<Value>& corners, const Sampler& at) {
  std::array<Eigen::Vector3d, 8> p;
  for (std::size_t c = 0; c < 8; ++c)
    p[c] = Eigen::Vector3d(at(corners.at(3 * c)), at(corners.at(3 * c + 1)), at(corners.at(3 * c + 2)));
  return p;
}

AnimationStream arm_stream(const ResolvedAnimation& a, const engine::Log& log) {
  if (!a.arm) throw std::invalid_argument("animation '" + a.spec.id + "' is not an arm animation");
  const ArmInputs& in = *a.arm;
  const FrameSpan span = frame_span(a.spec, log);
  const long long rows = log.rows();
  const double t0 = span.t0;
  const std::size_t frames = span.frames;
  const bool has_arm = !in.table.empty();

  AnimationStream out;
  out.header = animation_header(a.spec, ViewKind::kPerspective);
  Animation& h = out.header;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // the base

  // The TCP's path over every row (decimated), with the rows' times.
  std::vector<double> trail_times;
  std::vector<double> fk;
  std::vector<Eigen::Vector3d> jp;
  if (has_arm) {
    Polyline trail;
    Eigen::VectorXd q(static_cast<Eigen::Index>(in.q.size()));
    const long long step = std::max<long long>(1, rows / static_cast<long long>(kMaxPathPoints));
    for (long long r = 0; r < rows; ++r) {
      joints_of_row(in, log, r, q);
      joint_positions_into(in.table, q, fk, jp);
      grow_bounds(lo, hi, jp.back());
      if (r % step == 0 || r == rows - 1) {  // every step-th row, and the last
        trail.points.push_back(jp.back());
        trail_times.push_back(log.at(r, 0));
      }
    }
    trail.color = "#ff7f0e";
    trail.width = 2.0;
    trail.role = "trail";
    h.paths.push_back(std::move(trail));
  }
  Polyline planned;
  if (in.planned) {
    std::vector<Eigen::Vector3d> pts;
    const long long step = std::max<long long>(1, rows / static_cast<long long>(kMaxPathPoints));
    const auto add = [&](long long r) {
      planned.points.emplace_back((*in.planned)[0].at(log, r), (*in.planned)[1].at(log, r),
                                  (*in.planned)[2].at(log, r));
    };
    for (long long r = 0; r < rows; r += step) add(r);
    if ((rows - 1) % step != 0) add(rows - 1);
    planned.color = "#d62728";
    planned.width = 1.5;
    planned.dashed = true;
    planned.role = "planned";
    for (const auto& p : planned.points) grow_bounds(lo, hi, p);
  }
  const bool moving_before = in.cuboid && !same_in_every_row(*in.cuboid, log);
  const bool moving_after = in.cuboid_after && !same_in_every_row(*in.cuboid_after, log);

  auto source = std::make_unique<ArmFrames>(a, log, frames, t0, std::move(trail_times),
                                            moving_before, moving_after);
  // The bounds: everything any frame draws (one pass over the frame times, nothing kept).
  Sampler& at = source->sampler();
  for (std::size_t k = 0; k < frames; ++k) {
    at.seek(source->time_of(k));
    if (has_arm)
      for (const auto& p : source->pose()) grow_bounds(lo, hi, p);
    if (moving_before)
      for (const auto& p : cuboid_corners(*in.cuboid, at)) grow_bounds(lo, hi, p);
    if (moving_after)
      for (const auto& p : cuboid_corners(*in.cuboid_after, at)) grow_bounds(lo, hi, p);
  }
  // Cuboids that do not move: static lines, from the first row.
  std::vector<Polyline> cuboids;
  const auto emit = [&](const char* role, const char* color, bool dashed) -> Polyline& {
    cuboids.emplace_back();
    Polyline& l = cuboids.back();
    l.role = role;
    l.color = color;
    l.width = 2.0;
    l.dashed = dashed;
    return l;
  };
  at.seek(t0);
  if (in.cuboid && !moving_before) cuboid_lines(cuboid_corners(*in.cuboid, at), false, emit);
  if (in.cuboid_after && !moving_after) cuboid_lines(cuboid_corners(*in.cuboid_after, at), true, emit);
  for (const auto& l : cuboids)
    for (const auto& p : l.points) grow_bounds(lo, hi, p);

  // The floor grid over the bounds so far (base included), on kGridStep lines.
  const double gx0 = std::floor(lo.x() / kGridStep) * kGridStep - kGridStep;
  const double gx1 = std::ceil(hi.x() / kGridStep) * kGridStep + kGridStep;
  const double gy0 = std::floor(lo.y() / kGridStep) * kGridStep - kGridStep;
  const double gy1 = std::ceil(hi.y() / kGridStep) * kGridStep + kGridStep;
  for (double x = gx0; x <= gx1 + 1e-9; x += kGridStep)
    h.static_lines.push_back({{Eigen::Vector3d(x, gy0, 0.0), Eigen::Vector3d(x, gy1, 0.0)},
                              "#d0d0d0", 1.0, false, false, "grid"});
  for (double y = gy0; y <= gy1 + 1e-9; y += kGridStep)
    h.static_lines.push_back({{Eigen::Vector3d(gx0, y, 0.0), Eigen::Vector3d(gx1, y, 0.0)},
                              "#d0d0d0", 1.0, false, false, "grid"});
  grow_bounds(lo, hi, Eigen::Vector3d(gx0, gy0, 0.0));
  grow_bounds(lo, hi, Eigen::Vector3d(gx1, gy1, 0.0));
  h.static_lines.push_back({{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(kAxisLength, 0.0, 0.0)},
                            "#e41a1c", 3.0, false, false, "base_x"});
  h.static_lines.push_back({{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, kAxisLength, 0.0)},
                            "#4daf4a", 3.0, false, false, "base_y"});
  h.static_lines.push_back({{Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, kAxisLength)},
                            "#377eb8", 3.0, false, false, "base_z"});
  if (in.planned) h.static_lines.push_back(std::move(planned));
  for (auto& l : cuboids) h.static_lines.push_back(std::move(l));

  h.view.lo = lo;
  h.view.hi = hi;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double extent = std::max(1.0, (hi - lo).norm());
  h.view.target = centre;
  h.view.eye = centre + extent * Eigen::Vector3d(0.9, -1.1, 0.7);
  out.frames = std::move(source);
  return out;
}

Animation arm_animation(const ResolvedAnimation& a, const engine::Log& log) {
  return collect(arm_stream(a, log));
}

}  // namespace anim
