// The cobot animation (anim/cobot_scene.h).
#include "anim/cobot_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "anim/frame_fill.h"
#include "blocks/cobot/wheel_geometry.h"

namespace anim {

namespace {

const char* const kWheelColor[3] = {"#1f77b4", "#d62728", "#2ca02c"};
constexpr double kMargin = 0.1;          // m around everything drawn

Eigen::Vector3d lift(const Eigen::Vector2d& p) { return {p.x(), p.y(), 0.0}; }

// Every `step`-th row of (x, y), plus the last one, with the rows' times.
void row_path(const engine::Log& log, const Value& x, const Value& y, std::vector<Eigen::Vector3d>& points,
              std::vector<double>* times) {
  const long long n = log.rows();
  if (n <= 0) return;
  const long long step = std::max<long long>(1, n / static_cast<long long>(kMaxPathPoints));
  const auto add = [&](long long r) {
    points.emplace_back(x.at(log, r), y.at(log, r), 0.0);
    if (times) times->push_back(log.at(r, 0));
  };
  for (long long r = 0; r < n; r += step) add(r);
  if ((n - 1) % step != 0) add(n - 1);
}

bool is_constant(const Value& v) { return v.column < 0; }

// The frames of one cobot animation, each made when asked from the log.
class CobotFrames final : public FrameSource {
 public:
  CobotFrames(const ResolvedAnimation& a, const engine::Log& log, std::size_t frames, double t0,
              std::vector<double> path_times, bool static_ghost)
      : in_(*a.cobot), at_(log), frames_(frames), t0_(t0),
        step_(a.spec.speed / a.spec.fps), trail_(a.spec.trail), path_times_(std::move(path_times)),
        static_ghost_(static_ghost) {
    for (int i = 0; i < 3; ++i) {
      module_role_[i] = "module_" + std::to_string(i + 1);
      wheel_role_[i] = "wheel_" + std::to_string(i + 1);
      contact_role_[i] = "contact_" + std::to_string(i + 1);
    }
  }

  std::size_t size() const override { return frames_; }

  void frame(std::size_t k, Frame& f) override {
    const double t = t0_ + static_cast<double>(k) * step_;
    at_.seek(t);
    FrameFill fill(f, t);
    const Eigen::Vector3d c(at_(in_.X), at_(in_.Y), 0.0);
    const auto r = wheel_contacts(in_, at_);
    if (in_.reference && !static_ghost_) {
      Polyline& ghost = fill.line("ghost", "#9e9e9e", 1.5);
      ghost.closed = true;
      ghost.dashed = true;
      for (int i = 0; i < 3; ++i) ghost.points.push_back(ghost_point(i));
    }
    // The centre's path: the rows inside the trail window, then the current point.
    const double from_t = trail_ ? t - *trail_ : t0_;
    const auto first = std::lower_bound(path_times_.begin(), path_times_.end(), from_t);
    const auto last = std::upper_bound(first, path_times_.end(), t);
    fill.reveal(0, static_cast<std::size_t>(first - path_times_.begin()),
                static_cast<std::size_t>(last - first), c);

    Polyline& body = fill.line("body", "#404040", 2.5);
    body.closed = true;
    for (const auto& p : r) body.points.push_back(lift(p));
    for (int i = 0; i < 3; ++i) {
      Polyline& module = fill.line(module_role_[i], "#a0a0a0", 1.0);
      module.points.push_back(c);
      module.points.push_back(lift(r[i]));
      if (in_.wheels) {
        const Eigen::Vector3d half = wheel_half(i);
        Polyline& wheel = fill.line(wheel_role_[i], kWheelColor[i], 5.0);
        wheel.points.push_back(lift(r[i]) - half);
        wheel.points.push_back(lift(r[i]) + half);
      }
      fill.marker(contact_role_[i], kWheelColor[i], 3.0, lift(r[i]));
    }
    fill.marker("centre", "#000000", 4.0, c);
    char buf[96];
    if (in_.s)
      std::snprintf(buf, sizeof buf, "t = %.2f s   s = %.3f m", t, at_(*in_.s));
    else
      std::snprintf(buf, sizeof buf, "t = %.2f s", t);
    fill.label(buf, "top-left");
  }

  /// Corner i of the ghost at the sampler's time.
  Eigen::Vector3d ghost_point(int i) const {
    return lift(wheel_contact(at_(in_.X_ref), at_(in_.Y_ref), at_(in_.theta_ref), at_(in_.l_ref[i]),
                              at_(in_.alpha[i]), in_.l_u));
  }
  /// Half of wheel i's segment along its steering angle at the sampler's time.
  Eigen::Vector3d wheel_half(int i) const {
    if (!in_.wheels) return Eigen::Vector3d::Zero();
    const double phi = at_(in_.phi[i]) + (in_.phi_body ? at_(in_.theta) : 0.0);
    return {0.5 * kWheelLength * std::cos(phi), 0.5 * kWheelLength * std::sin(phi), 0.0};
  }
  Sampler& sampler() { return at_; }
  double time_of(std::size_t k) const { return t0_ + static_cast<double>(k) * step_; }

 private:
  const CobotInputs in_;
  Sampler at_;
  std::size_t frames_;
  double t0_, step_;
  std::optional<double> trail_;
  std::vector<double> path_times_;
  bool static_ghost_;
  std::string module_role_[3], wheel_role_[3], contact_role_[3];
};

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

AnimationStream cobot_stream(const ResolvedAnimation& a, const engine::Log& log) {
  if (!a.cobot) throw std::invalid_argument("animation '" + a.spec.id + "' is not a cobot animation");
  const CobotInputs& in = *a.cobot;
  const FrameSpan span = frame_span(a.spec, log);
  const double t0 = span.t0;
  const std::size_t frames = span.frames;

  AnimationStream out;
  out.header = animation_header(a.spec, ViewKind::kTop);
  Animation& h = out.header;
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(inf), hi = Eigen::Vector3d::Constant(-inf);

  bool static_ghost = false;
  if (in.reference) {
    Polyline reference;
    row_path(log, in.X_ref, in.Y_ref, reference.points, nullptr);
    reference.color = "#888888";
    reference.width = 1.5;
    reference.dashed = true;
    reference.role = "reference";
    for (const auto& p : reference.points) grow_bounds(lo, hi, p);
    h.static_lines.push_back(std::move(reference));
    static_ghost = is_constant(in.X_ref) && is_constant(in.Y_ref) && is_constant(in.theta_ref);
    for (int i = 0; i < 3; ++i) static_ghost = static_ghost && is_constant(in.l_ref[i]) && is_constant(in.alpha[i]);
  }
  Polyline path;
  std::vector<double> path_times;
  row_path(log, in.X, in.Y, path.points, &path_times);
  path.color = "#000000";
  path.width = 2.5;
  path.role = "path";
  h.paths.push_back(std::move(path));

  auto source = std::make_unique<CobotFrames>(a, log, frames, t0, std::move(path_times), static_ghost);
  // The bounds: everything any frame draws (one pass over the frame times, nothing kept).
  Sampler& at = source->sampler();
  for (std::size_t k = 0; k < frames; ++k) {
    at.seek(source->time_of(k));
    grow_bounds(lo, hi, Eigen::Vector3d(at(in.X), at(in.Y), 0.0));
    const auto r = wheel_contacts(in, at);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d half = source->wheel_half(i);
      grow_bounds(lo, hi, lift(r[i]) - half);
      grow_bounds(lo, hi, lift(r[i]) + half);
      if (in.reference) grow_bounds(lo, hi, source->ghost_point(i));
    }
  }
  if (static_ghost) {
    at.seek(t0);
    Polyline ghost;
    for (int i = 0; i < 3; ++i) ghost.points.push_back(source->ghost_point(i));
    ghost.color = "#9e9e9e";
    ghost.width = 1.5;
    ghost.closed = true;
    ghost.dashed = true;
    ghost.role = "ghost";
    h.static_lines.push_back(std::move(ghost));
  }
  if (!lo.allFinite() || !hi.allFinite()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d m(kMargin, kMargin, 0.0);
  h.view.lo = lo - m;
  h.view.hi = hi + m;
  h.view.lo.z() = h.view.hi.z() = 0.0;
  out.frames = std::move(source);
  return out;
}

Animation cobot_animation(const ResolvedAnimation& a, const engine::Log& log) {
  return collect(cobot_stream(a, log));
}

}  // namespace anim
