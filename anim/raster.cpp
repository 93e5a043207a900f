#include "anim/raster.h"

#include <cairo.h>

#include <Eigen/Geometry>  // cross products

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string_view>

namespace anim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFallbackFov = 45.0 * kPi / 180.0;  // vertical field of view without bounds
constexpr double kNear = 1e-2;                        // m: nearer than this is clipped away
constexpr double kReferenceHeight = 720.0;            // sizes in a scene are pixels at this height
constexpr double kFontSize = 20.0;
constexpr double kLabelPad = 14.0;
constexpr double kDash[] = {7.0, 5.0};
constexpr std::uint32_t kDefaultColor = 0xff333333;
constexpr std::uint32_t kLabelColor = 0xff202020;
constexpr int kMaxSide = 16384;
constexpr double kClipPad = 64.0;  // px beyond the image's edges that lines are kept to

void set_color(cairo_t* cr, std::uint32_t argb) {
  cairo_set_source_rgb(cr, ((argb >> 16) & 0xff) / 255.0, ((argb >> 8) & 0xff) / 255.0,
                       (argb & 0xff) / 255.0);
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Corners in the order top-left, top-right, bottom-left, bottom-right; an unknown name is
// top-left.
int corner_index(const std::string& corner) {
  static constexpr std::array<std::string_view, 4> kCorners = {"top-left", "top-right",
                                                               "bottom-left", "bottom-right"};
  for (std::size_t i = 0; i < kCorners.size(); ++i)
    if (corner == kCorners[i]) return static_cast<int>(i);
  return 0;
}

// Calls f(line) for every line of `text` (split at '\n'), each copied NUL-terminated into a
// fixed buffer (a longer line is cut): Cairo's toy text API wants C strings.
template <class F>
void for_each_line(const std::string& text, F&& f) {
  std::array<char, 512> buf{};
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::size_t n = std::min(end - start, buf.size() - 1);
    std::memcpy(buf.data(), text.data() + start, n);
    buf[n] = '\0';
    f(buf.data());
    start = end + 1;
  }
}

// Liang-Barsky: cuts the segment a-b to the box [x0, x1] x [y0, y1]; false when nothing of it
// is inside. a_cut / b_cut tell whether that end moved.
bool clip_to_box(Eigen::Vector2d& a, Eigen::Vector2d& b, double x0, double y0, double x1,
                 double y1, bool& a_cut, bool& b_cut) {
  const Eigen::Vector2d d = b - a;
  double u0 = 0, u1 = 1;
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - x0, x1 - a.x(), a.y() - y0, y1 - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
      continue;
    }
    const double u = q[i] / p[i];
    if (p[i] < 0)
      u0 = std::max(u0, u);
    else
      u1 = std::min(u1, u);
    if (u0 > u1) return false;
  }
  a_cut = u0 > 0;
  b_cut = u1 < 1;
  const Eigen::Vector2d a0 = a;
  if (a_cut) a = a0 + u0 * d;
  if (b_cut) b = a0 + u1 * d;
  return true;
}

int line_count(const std::string& text) {
  return 1 + static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

Projection make_projection(const View& view, int width, int height) {
  Projection pr;
  pr.kind = view.kind;
  pr.width = width;
  pr.height = height;
  const double margin = kMarginFraction * std::min(width, height);
  const double half_w = std::max(1.0, width / 2.0 - margin);
  const double half_h = std::max(1.0, height / 2.0 - margin);

  if (view.kind == ViewKind::kTop) {
    pr.wx = 0.5 * (view.lo.x() + view.hi.x());
    pr.wy = 0.5 * (view.lo.y() + view.hi.y());
    const double dx = std::abs(view.hi.x() - view.lo.x());
    const double dy = std::abs(view.hi.y() - view.lo.y());
    // empty bounds: 1 m across the smaller side
    const double sx = dx > 0 ? 2 * half_w / dx : std::numeric_limits<double>::infinity();
    const double sy = dy > 0 ? 2 * half_h / dy : std::numeric_limits<double>::infinity();
    pr.scale = std::min(sx, sy);
    if (!std::isfinite(pr.scale)) pr.scale = 2 * std::min(half_w, half_h);
    return pr;
  }

  pr.eye = view.eye;
  Eigen::Vector3d f = view.target - view.eye;
  pr.forward = f.norm() > 0 ? Eigen::Vector3d(f.normalized()) : Eigen::Vector3d(Eigen::Vector3d::UnitY());
  Eigen::Vector3d r = pr.forward.cross(Eigen::Vector3d::UnitZ());
  if (r.norm() < 1e-9) r = pr.forward.cross(Eigen::Vector3d::UnitY());  // looking straight down/up
  pr.right = r.normalized();
  pr.up = pr.right.cross(pr.forward);

  // The largest focal length that keeps all eight corners of the bounds inside the margin.
  double focal = std::numeric_limits<double>::infinity();
  bool usable = (view.hi - view.lo).norm() > 0;
  for (int k = 0; k < 8 && usable; ++k) {
    const Eigen::Vector3d c((k & 1 ? view.hi : view.lo).x(), (k & 2 ? view.hi : view.lo).y(),
                            (k & 4 ? view.hi : view.lo).z());
    const Eigen::Vector3d d = c - pr.eye;
    const double z = d.dot(pr.forward);
    if (z <= kNear) {
      usable = false;
      break;
    }
    const double x = std::abs(d.dot(pr.right)) / z, y = std::abs(d.dot(pr.up)) / z;
    if (x > 0) focal = std::min(focal, half_w / x);
    if (y > 0) focal = std::min(focal, half_h / y);
  }
  pr.focal = usable && std::isfinite(focal) ? focal : (height / 2.0) / std::tan(kFallbackFov / 2);
  return pr;
}

double camera_depth(const Projection& pr, const Eigen::Vector3d& p) {
  if (pr.kind == ViewKind::kTop) return std::numeric_limits<double>::infinity();
  return (p - pr.eye).dot(pr.forward);
}

Eigen::Vector2d world_to_pixel(const Projection& pr, const Eigen::Vector3d& p) {
  const double cx = pr.width / 2.0, cy = pr.height / 2.0;
  if (pr.kind == ViewKind::kTop)
    return {cx + pr.scale * (p.x() - pr.wx), cy - pr.scale * (p.y() - pr.wy)};
  const Eigen::Vector3d d = p - pr.eye;
  const double z = d.dot(pr.forward);
  return {cx + pr.focal * d.dot(pr.right) / z, cy - pr.focal * d.dot(pr.up) / z};
}

std::uint32_t parse_color(const std::string& color, std::uint32_t fallback) {
  if (color.empty() || color[0] != '#') return fallback;
  const std::size_t n = color.size() - 1;
  if (n != 6 && n != 3) return fallback;
  std::uint32_t rgb = 0;
  for (std::size_t i = 1; i < color.size(); ++i) {
    const int d = hex_digit(color[i]);
    if (d < 0) return fallback;
    rgb = n == 6 ? (rgb << 4) | d : (rgb << 8) | (d * 17);
  }
  return 0xff000000u | rgb;
}

Raster::Raster(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw std::invalid_argument("image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1x1 .. " +
                                std::to_string(kMaxSide) + "x" + std::to_string(kMaxSide));
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    const std::string why = cairo_status_to_string(cairo_surface_status(surface_));
    cairo_surface_destroy(surface_);
    throw std::runtime_error("cannot create a " + std::to_string(width) + "x" +
                             std::to_string(height) + " image: " + why);
  }
  // ARGB32 rows are 4-byte aligned already: rows are 4 * width bytes, no padding.
  if (cairo_image_surface_get_stride(surface_) != 4 * width) {
    cairo_surface_destroy(surface_);
    throw std::runtime_error("unexpected row stride of a Cairo image");
  }
  cr_ = cairo_create(surface_);
  cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, kFontSize * height / kReferenceHeight);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
}

Raster::~Raster() {
  cairo_destroy(cr_);
  cairo_surface_destroy(surface_);
  if (static_) cairo_surface_destroy(static_);
}

const unsigned char* Raster::data() const {
  return cairo_image_surface_get_data(surface_);
}

std::uint32_t Raster::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_)
    throw std::out_of_range("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") is outside the image");
  std::uint32_t v;
  std::memcpy(&v, data() + static_cast<std::size_t>(y) * 4 * width_ + 4 * x, 4);
  return v;  // native-endian ARGB32
}

namespace {

// Strokes the polyline of n points point(0) .. point(n - 1) (closed: back to point(0)) with the
// style of `style`. In a perspective view each segment is clipped at the near plane first.
template <class Point>
void stroke(cairo_t* cr, const Projection& pr, int width, int height, double s, std::size_t n,
            bool closed, const Polyline& style, Point&& point) {
  if (n < 2) return;
  cairo_new_path(cr);
  if (pr.kind != ViewKind::kPerspective) {
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d q = world_to_pixel(pr, point(i));
      if (i == 0)
        cairo_move_to(cr, q.x(), q.y());
      else
        cairo_line_to(cr, q.x(), q.y());
    }
    if (closed) cairo_close_path(cr);
  } else {
    const std::size_t segments = closed ? n : n - 1;
    bool open = false;  // a subpath is being drawn, its pen at the end of the last segment
    for (std::size_t i = 0; i < segments; ++i) {
      Eigen::Vector3d a = point(i), b = point((i + 1) % n);
      const double za = camera_depth(pr, a), zb = camera_depth(pr, b);
      if (za < kNear && zb < kNear) {
        open = false;
        continue;
      }
      const bool a_cut = za < kNear, b_cut = zb < kNear;
      if (a_cut) a = a + (b - a) * ((kNear - za) / (zb - za));
      if (b_cut) b = b + (a - b) * ((kNear - zb) / (za - zb));
      Eigen::Vector2d qa = world_to_pixel(pr, a), qb = world_to_pixel(pr, b);
      // Then to a rectangle a little larger than the image: a point just past the near
      // plane projects thousands of pixels away, where Cairo's fixed-point coordinates would
      // bend the visible part of the line.
      bool qa_cut = false, qb_cut = false;
      if (!clip_to_box(qa, qb, -kClipPad, -kClipPad, width + kClipPad, height + kClipPad,
                       qa_cut, qb_cut)) {
        open = false;
        continue;
      }
      if (!open || a_cut || qa_cut) cairo_move_to(cr, qa.x(), qa.y());
      cairo_line_to(cr, qb.x(), qb.y());
      open = !b_cut && !qb_cut;
    }
  }
  cairo_set_line_width(cr, style.width * s);
  if (style.dashed) {  // butt caps: round ones would close the gaps of a thick line
    const double dash[] = {kDash[0] * s, kDash[1] * s};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  }
  set_color(cr, parse_color(style.color, kDefaultColor));
  cairo_stroke(cr);
}

void stroke_line(cairo_t* cr, const Projection& pr, int width, int height, double s,
                 const Polyline& l) {
  stroke(cr, pr, width, height, s, l.points.size(), l.closed, l,
         [&](std::size_t i) -> const Eigen::Vector3d& { return l.points[i]; });
}

}  // namespace

void Raster::prepare_static(const Animation& header, const Projection& pr) {
  if (!static_) {
    static_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
    if (cairo_surface_status(static_) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(static_);
      static_ = nullptr;
      static_of_ = nullptr;
      return;  // draw() then draws the static lines itself
    }
  }
  cairo_t* cr = cairo_create(static_);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  set_color(cr, kBackground);
  cairo_paint(cr);
  const double s = height_ / kReferenceHeight;
  for (const Polyline& l : header.static_lines) stroke_line(cr, pr, width_, height_, s, l);
  cairo_destroy(cr);
  cairo_surface_flush(static_);
  static_of_ = &header;
}

void Raster::draw(const Frame& f, const Projection& pr) { draw_frame(nullptr, f, pr); }

void Raster::draw(const Animation& header, const Frame& f, const Projection& pr) {
  draw_frame(&header, f, pr);
}

void Raster::draw_frame(const Animation* header, const Frame& f, const Projection& pr) {
  cairo_t* cr = cr_;
  const double s = height_ / kReferenceHeight;
  if (header && static_ && static_of_ == header) {
    cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
    cairo_set_source_surface(cr, static_, 0, 0);
    cairo_paint(cr);
    cairo_set_operator(cr, CAIRO_OPERATOR_OVER);
  } else {
    set_color(cr, kBackground);
    cairo_paint(cr);
    if (header)
      for (const Polyline& l : header->static_lines) stroke_line(cr, pr, width_, height_, s, l);
  }
  if (header) {
    for (const PathReveal& r : f.reveals) {
      if (r.path >= header->paths.size()) continue;
      const Polyline& p = header->paths[r.path];
      const std::size_t first = std::min(r.first, p.points.size());
      const std::size_t count = std::min(r.count, p.points.size() - first);
      stroke(cr, pr, width_, height_, s, count + 1, false, p,
             [&](std::size_t i) -> const Eigen::Vector3d& {
               return i < count ? p.points[first + i] : r.head;
             });
    }
  }
  const bool persp = pr.kind == ViewKind::kPerspective;
  const auto fill_marker = [&](const Marker& m) {
    if (persp && camera_depth(pr, m.p) < kNear) return;
    const Eigen::Vector2d q = world_to_pixel(pr, m.p);
    cairo_new_path(cr);
    cairo_arc(cr, q.x(), q.y(), m.radius * s, 0, 2 * kPi);
    set_color(cr, parse_color(m.color, kDefaultColor));
    cairo_fill(cr);
  };
  if (!persp) {
    for (const Polyline& l : f.lines) stroke_line(cr, pr, width_, height_, s, l);
    cairo_set_dash(cr, nullptr, 0, 0);
    for (const Marker& m : f.markers) fill_marker(m);
  } else {
    // Painter's order: the frame's lines and markers from the farthest to the nearest (a
    // line's depth is the mean of its points'), so that what is nearer covers what is behind.
    order_.clear();
    for (std::size_t i = 0; i < f.lines.size(); ++i) {
      const auto& pts = f.lines[i].points;
      double d = 0;
      for (const auto& p : pts) d += camera_depth(pr, p);
      order_.push_back({pts.empty() ? 0.0 : d / static_cast<double>(pts.size()), i, false});
    }
    for (std::size_t i = 0; i < f.markers.size(); ++i)
      order_.push_back({camera_depth(pr, f.markers[i].p), i, true});
    std::sort(order_.begin(), order_.end(), [](const DepthItem& a, const DepthItem& b) {
      if (a.depth != b.depth) return a.depth > b.depth;
      if (a.marker != b.marker) return !a.marker;  // at one depth, lines under markers
      return a.index < b.index;
    });
    for (const DepthItem& item : order_) {
      if (item.marker) {
        fill_marker(f.markers[item.index]);
      } else {
        stroke_line(cr, pr, width_, height_, s, f.lines[item.index]);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
    }
  }

  // Labels: the lines of a corner stacked from its edge in their order (bottom corners upwards
  // from the bottom edge, so that the last line sits lowest).
  if (!f.labels.empty()) {
    std::array<int, 4> total{}, used{};
    for (const Label& lb : f.labels) total[corner_index(lb.corner)] += line_count(lb.text);
    cairo_font_extents_t fe;
    cairo_font_extents(cr, &fe);
    const double pad = kLabelPad * s;
    set_color(cr, kLabelColor);
    for (const Label& lb : f.labels) {
      const int c = corner_index(lb.corner);
      for_each_line(lb.text, [&](const char* line) {
        const int k = used[c]++;
        const bool bottom = c >= 2, right = c % 2 == 1;
        const double y = bottom ? height_ - pad - fe.descent - (total[c] - 1 - k) * fe.height
                                : pad + fe.ascent + k * fe.height;
        double x = pad;
        if (right) {
          cairo_text_extents_t te;
          cairo_text_extents(cr, line, &te);
          x = width_ - pad - te.x_advance;
        }
        cairo_move_to(cr, x, y);
        cairo_show_text(cr, line);
      });
    }
  }
  cairo_surface_flush(surface_);
}

}  // namespace anim
