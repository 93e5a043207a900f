// anim/raster.h: the world-to-pixel mapping (against values worked out by hand) and frames drawn
// to pixels (a primitive's colour where the mapping puts it, the background elsewhere).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "anim/raster.h"

namespace {

using anim::Frame;
using anim::Label;
using anim::Marker;
using anim::Polyline;
using anim::Projection;
using anim::Raster;
using anim::View;
using anim::ViewKind;
using anim::world_to_pixel;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr std::uint32_t kRed = 0xffff0000, kBlue = 0xff0000ff;

View top_view(Vector3d lo, Vector3d hi) {
  View v;
  v.kind = ViewKind::kTop;
  v.lo = lo;
  v.hi = hi;
  return v;
}

std::uint32_t at(const Raster& r, const Vector2d& q) {
  return r.pixel(static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())));
}

// Pixels of the rectangle [x0, x1) x [y0, y1) that are not the background.
int inked(const Raster& r, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += r.pixel(x, y) != anim::kBackground;
  return n;
}

}  // namespace

TEST_CASE("raster: the top view fits the bounds with equal axis scales and the margin") {
  // 1280x720, margin 5 % of 720 = 36 px: room 1208 x 648 px for 4 m x 2 m, so the scale is
  // min(1208 / 4, 648 / 2) = 302 px/m, the bounds' centre (2, 1) at the image centre (640, 360).
  const Projection pr = anim::make_projection(top_view({0, 0, 0}, {4, 2, 0}), 1280, 720);
  const double eps = 1e-9;  // the mapping is a few exact-ish floating-point operations
  Vector2d q = world_to_pixel(pr, {2, 1, 0});
  CHECK(q.x() == doctest::Approx(640).epsilon(eps));
  CHECK(q.y() == doctest::Approx(360).epsilon(eps));
  q = world_to_pixel(pr, {0, 1, 0});  // the left edge lies on the margin
  CHECK(q.x() == doctest::Approx(36).epsilon(eps));
  q = world_to_pixel(pr, {4, 2, 0});  // y up: the top edge at 360 - 302
  CHECK(q.x() == doctest::Approx(1244).epsilon(eps));
  CHECK(q.y() == doctest::Approx(58).epsilon(eps));
  q = world_to_pixel(pr, {3, 0, 5});  // z does not matter from above
  CHECK(q.x() == doctest::Approx(942).epsilon(eps));
  CHECK(q.y() == doctest::Approx(662).epsilon(eps));

  // A tall region: the height decides (648 / 6 = 108 px/m), x centred.
  const Projection tall = anim::make_projection(top_view({-1, -3, 0}, {1, 3, 0}), 1280, 720);
  q = world_to_pixel(tall, {1, -3, 0});
  CHECK(q.x() == doctest::Approx(640 + 108).epsilon(eps));
  CHECK(q.y() == doctest::Approx(684).epsilon(eps));
}

TEST_CASE("raster: the perspective view puts the target in the centre and fits the bounds") {
  View v;
  v.kind = ViewKind::kPerspective;
  v.lo = {-1, -1, 0};
  v.hi = {1, 1, 1.2};
  v.eye = {3, -3, 2};
  v.target = {0, 0, 0.5};
  const Projection pr = anim::make_projection(v, 1280, 720);
  Vector2d q = world_to_pixel(pr, v.target);
  CHECK(q.x() == doctest::Approx(640).epsilon(1e-9));
  CHECK(q.y() == doctest::Approx(360).epsilon(1e-9));
  // World z is up on the screen: a point straight above the target is straight above it.
  q = world_to_pixel(pr, {0, 0, 1});
  CHECK(q.x() == doctest::Approx(640).epsilon(1e-9));
  CHECK(q.y() < 360 - 10);
  // The nearer of two points at the same offset from the target is drawn farther from the
  // centre (a pinhole, not a parallel projection).
  const Vector3d toward_eye = (v.eye - v.target).normalized();
  const Vector3d side = Vector3d(1, 1, 0).normalized();  // perpendicular to the view direction
  const double near_off = (world_to_pixel(pr, v.target + 0.5 * toward_eye + 0.3 * side) -
                           world_to_pixel(pr, v.target + 0.5 * toward_eye))
                              .norm();
  const double far_off = (world_to_pixel(pr, v.target - 0.5 * toward_eye + 0.3 * side) -
                          world_to_pixel(pr, v.target - 0.5 * toward_eye))
                             .norm();
  CHECK(near_off > far_off * 1.1);
  // Every corner of the bounds inside the 36-px margin, and the fit tight: one corner on it.
  double closest = 1e9;
  for (int k = 0; k < 8; ++k) {
    const Vector3d c(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1.2 : 0);
    q = world_to_pixel(pr, c);
    CHECK(q.x() >= 36 - 1e-6);
    CHECK(q.x() <= 1244 + 1e-6);
    CHECK(q.y() >= 36 - 1e-6);
    CHECK(q.y() <= 684 + 1e-6);
    closest = std::min({closest, q.x() - 36, 1244 - q.x(), q.y() - 36, 684 - q.y()});
  }
  CHECK(std::abs(closest) < 1e-6);
}

TEST_CASE("raster: a marker is drawn where world_to_pixel puts it, the background elsewhere") {
  const View v = top_view({0, 0, 0}, {4, 2, 0});
  const Projection pr = anim::make_projection(v, 1280, 720);
  Frame f;
  f.markers.push_back(Marker{{1, 0.5, 0}, "#ff0000", 6, "tcp"});
  f.markers.push_back(Marker{{3.2, 1.7, 0}, "#00f", 6, "other"});  // "#rgb" too
  Raster r(1280, 720);
  r.draw(f, pr);
  const Vector2d a = world_to_pixel(pr, {1, 0.5, 0}), b = world_to_pixel(pr, {3.2, 1.7, 0});
  CHECK(at(r, a) == kRed);
  CHECK(at(r, b) == kBlue);
  // 4 px off the centre is still inside the 6-px disc; 10 px off is not.
  CHECK(at(r, a + Vector2d(4, 0)) == kRed);
  CHECK(at(r, a + Vector2d(0, -4)) == kRed);
  CHECK(at(r, a + Vector2d(10, 0)) == anim::kBackground);
  CHECK(at(r, a + Vector2d(0, 10)) == anim::kBackground);
  CHECK(r.pixel(0, 0) == anim::kBackground);
  CHECK(r.pixel(640, 360) == anim::kBackground);
  // Only the two discs are inked: 2 pi 6^2 = 226 pixels, plus their antialiased rims; between
  // the areas of discs of radius 5 and 7 (157 and 308 pixels).
  const int n = inked(r, 0, 0, 1280, 720);
  CHECK(n > 157);
  CHECK(n < 308);

  // Drawing the next frame clears the last one.
  Frame g;
  g.markers.push_back(Marker{{3, 1, 0}, "#ff0000", 6, "tcp"});
  r.draw(g, pr);
  CHECK(at(r, a) == anim::kBackground);
  CHECK(at(r, world_to_pixel(pr, {3, 1, 0})) == kRed);
  // The radius is in pixels at a 720-pixel-high image: at 360 high it is halved.
  Raster half(640, 360);
  const Projection hp = anim::make_projection(v, 640, 360);
  half.draw(g, hp);
  const Vector2d c = world_to_pixel(hp, {3, 1, 0});
  CHECK(at(half, c) == kRed);
  CHECK(at(half, c + Vector2d(5, 0)) == anim::kBackground);
}

TEST_CASE("raster: polylines (open, closed, dashed) and labels in their corners") {
  const View v = top_view({0, 0, 0}, {4, 2, 0});
  const Projection pr = anim::make_projection(v, 1280, 720);
  Raster r(1280, 720);

  Frame f;
  Polyline tri;  // a closed triangle: its closing edge (0.5, 1.5) -> (0.5, 0.5) is drawn too
  tri.points = {{0.5, 0.5, 0}, {1.5, 0.5, 0}, {0.5, 1.5, 0}};
  tri.closed = true;
  tri.width = 4;
  tri.color = "#ff0000";
  f.lines.push_back(tri);
  r.draw(f, pr);
  CHECK(at(r, world_to_pixel(pr, {1.0, 0.5, 0})) == kRed);
  CHECK(at(r, world_to_pixel(pr, {0.5, 1.0, 0})) == kRed);
  CHECK(at(r, world_to_pixel(pr, {1.0, 1.0, 0})) == kRed);
  CHECK(at(r, world_to_pixel(pr, {0.8, 0.8, 0})) == anim::kBackground);  // inside: not filled
  f.lines[0].closed = false;
  r.draw(f, pr);
  CHECK(at(r, world_to_pixel(pr, {0.5, 1.0, 0})) == anim::kBackground);

  // A dashed line along y = 1.8 m: inked and blank pixels alternate along it (dashes of 7 px,
  // gaps of 5 px: about 900 px long, some 500 px inked and 400 blank).
  Frame d;
  Polyline dash;
  dash.points = {{0.2, 1.8, 0}, {3.8, 1.8, 0}};
  dash.width = 3;
  dash.dashed = true;
  dash.color = "#0000ff";
  d.lines.push_back(dash);
  r.draw(d, pr);
  const Vector2d p0 = world_to_pixel(pr, {0.5, 1.8, 0}), p1 = world_to_pixel(pr, {3.5, 1.8, 0});
  int on = 0, off = 0;
  for (int x = static_cast<int>(p0.x()); x < static_cast<int>(p1.x()); ++x)
    (r.pixel(x, static_cast<int>(std::floor(p0.y()))) == kBlue ? on : off) += 1;
  CHECK(on > 200);
  CHECK(off > 200);
  dash.dashed = false;
  d.lines[0] = dash;
  r.draw(d, pr);
  on = 0;
  for (int x = static_cast<int>(p0.x()); x < static_cast<int>(p1.x()); ++x)
    on += r.pixel(x, static_cast<int>(std::floor(p0.y()))) == kBlue;
  CHECK(on == static_cast<int>(p1.x()) - static_cast<int>(p0.x()));

  // Labels ink their own corner and no other (the margin band holds no geometry here).
  Frame l;
  l.labels.push_back(Label{"t = 1.50 s", "top-left"});
  l.labels.push_back(Label{"s = 0.25\nsecond line", "bottom-right"});
  r.draw(l, pr);
  CHECK(inked(r, 0, 0, 320, 120) > 30);         // top-left
  CHECK(inked(r, 960, 600, 1280, 720) > 60);    // bottom-right, two lines
  CHECK(inked(r, 960, 0, 1280, 120) == 0);      // top-right
  CHECK(inked(r, 0, 600, 320, 720) == 0);       // bottom-left
  CHECK(inked(r, 320, 120, 960, 600) == 0);     // the middle
}

TEST_CASE("raster: a perspective line through the eye's plane is clipped, not wrapped around") {
  View v;
  v.kind = ViewKind::kPerspective;
  v.lo = {-1, -1, 0};
  v.hi = {1, 1, 1};
  v.eye = {0, -3, 0.5};
  v.target = {0, 0, 0.5};  // looking along +y
  const Projection pr = anim::make_projection(v, 640, 360);
  CHECK(anim::camera_depth(pr, {0, 0, 0.5}) == doctest::Approx(3));
  CHECK(anim::camera_depth(pr, {0, -5, 0.5}) == doctest::Approx(-2));
  Frame f;
  Polyline l;  // from behind the camera, below the eye, to the target's left
  l.points = {{-0.5, -6, 0.0}, {-0.5, 0, 0.5}};
  l.width = 8;  // 4 px at 360 px high
  l.color = "#ff0000";
  f.lines.push_back(l);
  Raster r(640, 360);
  r.draw(f, pr);
  // The visible part runs from the bottom-left edge of the image to (-0.5, 0, 0.5)'s pixel, to
  // the left of the centre; the right half stays blank (an unclipped projection of the point
  // behind the eye would land on the right, mirrored). A point of the segment 2 m in front
  // of the eye is on the drawn line.
  const Vector2d q = world_to_pixel(pr, {-0.5, 0, 0.5});
  CHECK(q.x() < 320);
  const Vector3d mid = l.points[0] + (5.0 / 6.0) * (l.points[1] - l.points[0]);
  CHECK(anim::camera_depth(pr, mid) == doctest::Approx(2));
  CHECK(at(r, world_to_pixel(pr, mid)) == kRed);
  CHECK(inked(r, 330, 0, 640, 360) == 0);
}

TEST_CASE("raster: colours and sizes") {
  CHECK(anim::parse_color("#1f77b4", 0) == 0xff1f77b4);
  CHECK(anim::parse_color("#ABC", 0) == 0xffaabbcc);
  CHECK(anim::parse_color("", 7) == 7);
  CHECK(anim::parse_color("red", 7) == 7);
  CHECK(anim::parse_color("#12345", 7) == 7);
  CHECK(anim::parse_color("#12345g", 7) == 7);
  CHECK_THROWS_AS(Raster(0, 10), std::invalid_argument);
  CHECK_THROWS_AS(Raster(10, 20000), std::invalid_argument);
  Raster r(3, 2);
  CHECK_THROWS_AS(r.pixel(3, 0), std::out_of_range);
}

// A header's static lines and a frame's reveal of a path: drawn as the same lines would be in
// the frame itself (flattened), with the static picture prepared once or drawn each time; and
// the revealed part only: a point of the path after the reveal is background.
TEST_CASE("raster: static lines and revealed paths draw as the flattened frame, pixel for pixel") {
  anim::Animation h;
  h.view = top_view({0, 0, 0}, {16, 9, 0});
  Polyline grid;
  grid.role = "grid";
  grid.color = "#bbbbbb";
  grid.points = {{1, 1, 0}, {15, 1, 0}};
  Polyline ref;
  ref.role = "reference";
  ref.color = "#555555";
  ref.dashed = true;
  ref.closed = true;
  ref.points = {{2, 2, 0}, {14, 2, 0}, {14, 8, 0}};
  h.static_lines = {grid, ref};
  Polyline path;
  path.role = "path";
  path.color = "#ff0000";
  path.width = 16;  // 4 pixels at 180 high: its centre pixels fully covered
  for (int i = 0; i <= 10; ++i) path.points.emplace_back(3 + i, 5, 0);  // x = 3 .. 13 at y = 5
  h.paths = {path};
  Frame f;
  f.reveals = {{0, 0, 4, Vector3d(6.5, 5, 0)}};  // x = 3 .. 6, then the head at 6.5
  f.markers = {Marker{Vector3d(8, 7, 0), "#0000ff", 6, "centre"}};

  const Projection pr = anim::make_projection(h.view, 320, 180);
  Raster direct(320, 180), cached(320, 180), flat(320, 180);
  direct.draw(h, f, pr);
  cached.prepare_static(h, pr);
  cached.draw(h, f, pr);
  flat.draw(anim::flattened(h, f), pr);
  int differ_cached = 0, differ_flat = 0;
  for (int y = 0; y < 180; ++y)
    for (int x = 0; x < 320; ++x) {
      differ_cached += direct.pixel(x, y) != cached.pixel(x, y);
      differ_flat += direct.pixel(x, y) != flat.pixel(x, y);
    }
  CHECK(differ_cached == 0);
  CHECK(differ_flat == 0);
  CHECK(at(direct, world_to_pixel(pr, {4.5, 5, 0})) == kRed);     // revealed
  CHECK(at(direct, world_to_pixel(pr, {6.3, 5, 0})) == kRed);     // towards the head
  CHECK(at(direct, world_to_pixel(pr, {9, 5, 0})) == anim::kBackground);  // not yet revealed
  CHECK(at(direct, world_to_pixel(pr, {8, 1, 0})) != anim::kBackground);  // the grid line
  CHECK(at(direct, world_to_pixel(pr, {8, 7, 0})) == kBlue);

  // The frame alone (no header): neither the static lines nor the path.
  Raster alone(320, 180);
  alone.draw(f, pr);
  CHECK(at(alone, world_to_pixel(pr, {4.5, 5, 0})) == anim::kBackground);
  CHECK(at(alone, world_to_pixel(pr, {8, 1, 0})) == anim::kBackground);
}

// Painter's order in a perspective view: of two markers on one line of sight, and of a marker
// and a line crossing it, the nearer covers the farther whatever their order in the frame.
TEST_CASE("raster: perspective frames are drawn from the farthest to the nearest") {
  View v;
  v.kind = ViewKind::kPerspective;
  v.lo = {-1, -1, 0};
  v.hi = {1, 1, 1.2};
  v.eye = {3, -3, 2};
  v.target = {0, 0, 0.5};
  const Projection pr = anim::make_projection(v, 320, 180);
  const Vector3d toward_eye = (v.eye - v.target).normalized();
  const Vector3d near = v.target + 0.8 * toward_eye, far = v.target - 0.8 * toward_eye;
  const Vector2d q = world_to_pixel(pr, v.target);
  CHECK((world_to_pixel(pr, near) - q).norm() < 1e-9);  // one line of sight
  CHECK((world_to_pixel(pr, far) - q).norm() < 1e-9);
  for (bool near_first : {true, false}) {
    Frame f;
    const Marker n{near, "#ff0000", 8, "near"}, fa{far, "#0000ff", 40, "far"};  // 2 and 10 px
    f.markers = near_first ? std::vector<Marker>{n, fa} : std::vector<Marker>{fa, n};
    Raster r(320, 180);
    r.draw(f, pr);
    CHECK(at(r, q) == kRed);
    // the far marker is larger: its rim shows around the near one
    CHECK(at(r, q + Vector2d(0, 6)) == kBlue);
  }
  // A thick line behind a marker, listed after it: the marker stays on top.
  const Vector3d side = Vector3d(1, 1, 0).normalized();
  Frame f;
  f.markers = {Marker{near, "#ff0000", 8, "near"}};
  Polyline l;
  l.role = "link";
  l.color = "#0000ff";
  l.width = 12;
  l.points = {far - side, far + side};
  f.lines = {l};
  Raster r(320, 180);
  r.draw(f, pr);
  CHECK(at(r, q) == kRed);
}
