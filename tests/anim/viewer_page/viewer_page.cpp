// Writes the two viewer pages that tests/anim/viewer_check.sh opens in headless Chromium:
//   DIR/top.html          a top view: static lines (a closed outline, a grid), a dashed path
//                         revealed the same in every frame, and one marker, role "centre",
//                         moving along y = 6 from x = 3 to x = 13 (21 frames, 10 fps, 2 s);
//   DIR/perspective.html  a perspective view: a floor grid, base axes (static), a fixed two-link chain
//                         and one marker, role "centre", moving on a circle at z = 1.
// Only the marker moves, so two pictures of a page differ only around it.
// usage: anim_viewer_page DIR
#include <cmath>
#include <exception>
#include <filesystem>
#include <iostream>
#include <numbers>

#include "anim/html.h"

namespace {

anim::Polyline line(const std::string& role, const std::string& colour,
                    std::vector<Eigen::Vector3d> pts, bool closed = false, bool dashed = false) {
  anim::Polyline l;
  l.role = role;
  l.color = colour;
  l.points = std::move(pts);
  l.closed = closed;
  l.dashed = dashed;
  return l;
}

anim::Animation top_scene() {
  anim::Animation a;
  a.id = "top";
  a.kind = "cobot";
  a.fps = 10;
  a.view.kind = anim::ViewKind::kTop;
  a.view.lo = {0, 0, 0};
  a.view.hi = {16, 9, 0};
  // The outline and the grid as static lines (written once); the dashed path as a path every
  // frame reveals the same part of (its first two points, then the head at its last one).
  a.static_lines.push_back(line("reference", "#555555", {{0.5, 0.5, 0}, {15.5, 0.5, 0}, {15.5, 8.5, 0}, {0.5, 8.5, 0}}, true));
  for (int i = 2; i <= 14; i += 4) a.static_lines.push_back(line("grid", "#bbbbbb", {{double(i), 0.5, 0}, {double(i), 3.5, 0}}));
  a.paths.push_back(line("path", "#1f77b4", {{1, 2, 0}, {6, 2, 0}, {11, 2, 0}, {13, 2, 0}}, false, true));
  for (int k = 0; k <= 20; ++k) {
    anim::Frame f;
    f.t = k / 10.0;
    f.reveals.push_back({0, 0, 2, Eigen::Vector3d(15, 2, 0)});
    f.markers.push_back({Eigen::Vector3d(3 + 0.5 * k, 6, 0), "#d62728", 10, "centre"});
    f.labels.push_back({"t = " + std::to_string(f.t).substr(0, 4) + " s", "top-left"});
    a.frames.push_back(std::move(f));
  }
  return a;
}

anim::Animation perspective_scene() {
  anim::Animation a;
  a.id = "perspective";
  a.kind = "arm";
  a.fps = 10;
  a.view.kind = anim::ViewKind::kPerspective;
  a.view.lo = {-1.5, -1.5, 0};
  a.view.hi = {1.5, 1.5, 1.5};
  a.view.eye = {3.5, -3.5, 2.5};
  a.view.target = {0, 0, 0.6};
  // The grid and the base frame as static lines; the chain as a line of every frame.
  std::vector<anim::Polyline> fixed;
  for (int i = -3; i <= 3; ++i) {
    const double u = 0.5 * i;
    a.static_lines.push_back(line("grid", "#cccccc", {{u, -1.5, 0}, {u, 1.5, 0}}));
    a.static_lines.push_back(line("grid", "#cccccc", {{-1.5, u, 0}, {1.5, u, 0}}));
  }
  a.static_lines.push_back(line("base_x", "#ff0000", {{0, 0, 0}, {0.4, 0, 0}}));
  a.static_lines.push_back(line("base_y", "#00aa00", {{0, 0, 0}, {0, 0.4, 0}}));
  a.static_lines.push_back(line("base_z", "#0000ff", {{0, 0, 0}, {0, 0, 0.4}}));
  fixed.push_back(line("link_1", "#444444", {{0, 0, 0}, {0, 0, 0.6}, {0.6, 0.6, 0.6}}));
  for (int k = 0; k <= 20; ++k) {
    anim::Frame f;
    f.t = k / 10.0;
    f.lines = fixed;
    const double phi = std::numbers::pi * k / 20.0;
    f.markers.push_back({Eigen::Vector3d(std::cos(phi), std::sin(phi), 1.0), "#d62728", 10, "centre"});
    a.frames.push_back(std::move(f));
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: anim_viewer_page DIR\n";
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    anim::write_viewer(top_scene(), dir / "top.html");
    anim::write_viewer(perspective_scene(), dir / "perspective.html");
  } catch (const std::exception& e) {
    std::cerr << "anim_viewer_page: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
