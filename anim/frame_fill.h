#pragma once
// Filling a Frame again for the next frame time without allocating (the scene builders' frame
// sources): the frame's vectors and strings keep their memory; what this frame does not use is
// dropped at the end.
#include <string_view>

#include "anim/scene.h"

namespace anim {

class FrameFill {
 public:
  FrameFill(Frame& f, double t) : f_(f) { f.t = t; }
  ~FrameFill() {
    f_.lines.resize(lines_);
    f_.markers.resize(markers_);
    f_.labels.resize(labels_);
    f_.reveals.resize(reveals_);
  }
  FrameFill(const FrameFill&) = delete;
  FrameFill& operator=(const FrameFill&) = delete;

  /// The next line, without points, open and solid.
  Polyline& line(std::string_view role, std::string_view color, double width) {
    if (lines_ == f_.lines.size()) f_.lines.emplace_back();
    Polyline& l = f_.lines[lines_++];
    l.points.clear();
    l.role.assign(role);
    l.color.assign(color);
    l.width = width;
    l.closed = false;
    l.dashed = false;
    return l;
  }
  void marker(std::string_view role, std::string_view color, double radius, const Eigen::Vector3d& p) {
    if (markers_ == f_.markers.size()) f_.markers.emplace_back();
    Marker& m = f_.markers[markers_++];
    m.role.assign(role);
    m.color.assign(color);
    m.radius = radius;
    m.p = p;
  }
  void label(std::string_view text, std::string_view corner) {
    if (labels_ == f_.labels.size()) f_.labels.emplace_back();
    Label& l = f_.labels[labels_++];
    l.text.assign(text);
    l.corner.assign(corner);
  }
  void reveal(std::size_t path, std::size_t first, std::size_t count, const Eigen::Vector3d& head) {
    if (reveals_ == f_.reveals.size()) f_.reveals.emplace_back();
    f_.reveals[reveals_++] = {path, first, count, head};
  }

 private:
  Frame& f_;
  std::size_t lines_ = 0, markers_ = 0, labels_ = 0, reveals_ = 0;
};

}  // namespace anim
