#pragma once
// A scene to draw: per frame the primitives of one animation (anim/raster.h draws them to pixels,
// anim/html.h to a three.js page). World units are metres; each primitive's role names what it
// is ("wheel_1", "body", "path", "reference", "ghost", "link_3", "tcp", "trail", "grid",
// "base_x"), so tests and viewers can find it.
#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace anim {

struct Polyline {
  std::vector<Eigen::Vector3d> points;
  std::string color;  // "#rrggbb"
  double width = 1.5; // pixels at 1280x720
  bool closed = false;
  bool dashed = false;
  std::string role;
};

struct Marker {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  std::string color;  // "#rrggbb"
  double radius = 4;  // pixels at 1280x720
  std::string role;
};

struct Label {
  std::string text;
  std::string corner = "top-left";  // top-left, top-right, bottom-left, bottom-right
};

struct Frame {
  double t = 0;  // simulated time, s
  std::vector<Polyline> lines;
  std::vector<Marker> markers;
  std::vector<Label> labels;
};

enum class ViewKind { kTop, kPerspective };

struct View {
  ViewKind kind = ViewKind::kTop;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // world bounds of all frames
  Eigen::Vector3d eye{3, -3, 2}, target{0, 0, 0.5};  // kPerspective
};

/// Most points a path (trail, reference, planned path) keeps: a longer one is decimated to every
/// k-th point plus its last, k = n / kMaxPathPoints.
inline constexpr std::size_t kMaxPathPoints = 4000;

/// Widen the bounds [lo, hi] to hold p (a point that is not finite is skipped).
inline void grow_bounds(Eigen::Vector3d& lo, Eigen::Vector3d& hi, const Eigen::Vector3d& p) {
  if (!p.allFinite()) return;
  lo = lo.cwiseMin(p);
  hi = hi.cwiseMax(p);
}

struct Animation {
  std::string id, kind;  // kind: "cobot" or "arm"
  double fps = 30, speed = 1;  // frames per second of video; simulated seconds per video second
  int width = 1280, height = 720;
  View view;
  std::vector<Frame> frames;
};

}  // namespace anim
