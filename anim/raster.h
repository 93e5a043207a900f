#pragma once
// Frames of an animation (anim/scene.h) drawn to pixels with Cairo.
//
// One mapping from world (metres) to pixels, world_to_pixel(), is used for drawing and by
// anyone who wants to know where a point lands in the image:
//   top view          the x-y plane seen from above, x to the right and y up, with one scale
//                     for both axes, chosen so that View::lo..hi fits the image with a margin
//                     of kMarginFraction of the image's smaller side on every side, centred;
//   perspective view  a pinhole camera at View::eye looking at View::target, world z up on
//                     the screen, the target in the image's centre, the focal length chosen so
//                     that the eight corners of View::lo..hi fit with the same margin (a 45°
//                     vertical field of view when the bounds are empty or reach behind the eye).
// Pixel coordinates: x to the right, y down, from the top-left corner of the image; pixel (i, j)
// covers [i, i + 1) x [j, j + 1), so the pixel a point lands in is (floor(x), floor(y)).
//
// Sizes in a scene (line widths, marker radii) are pixels at a 720-pixel-high image and scale
// with the height; label text likewise.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "anim/scene.h"

typedef struct _cairo_surface cairo_surface_t;
typedef struct _cairo cairo_t;

namespace anim {

/// Margin around the view's bounds, as a fraction of the image's smaller side.
inline constexpr double kMarginFraction = 0.05;
/// The image's background colour (every pixel no primitive covers).
inline constexpr std::uint32_t kBackground = 0xffffffff;  // opaque white, as 0xAARRGGBB

/// The world-to-pixel mapping of one view at one image size, computed once per animation.
struct Projection {
  ViewKind kind = ViewKind::kTop;
  int width = 0, height = 0;
  // top view: pixel = (cx + s (x - wx), cy - s (y - wy))
  double scale = 1, wx = 0, wy = 0;
  // perspective: camera axes (right, up, forward), eye and focal length in pixels
  Eigen::Vector3d eye = Eigen::Vector3d::Zero(), right = Eigen::Vector3d::UnitX(),
                  up = Eigen::Vector3d::UnitZ(), forward = Eigen::Vector3d::UnitY();
  double focal = 1;
};

/// The mapping of `view` onto a width x height image (see the top of this file).
Projection make_projection(const View& view, int width, int height);

/// Where world point p lands: pixel coordinates (x right, y down). For a perspective view a
/// point at or behind the eye's plane has no image: use camera_depth() to tell.
Eigen::Vector2d world_to_pixel(const Projection& pr, const Eigen::Vector3d& p);

/// Distance of p in front of the camera along its viewing direction (perspective); +infinity
/// for a top view.
double camera_depth(const Projection& pr, const Eigen::Vector3d& p);

/// "#rrggbb" or "#rgb" as 0xffRRGGBB; `fallback` for anything else (an empty colour too).
std::uint32_t parse_color(const std::string& color, std::uint32_t fallback);

/// An image the frames of one animation are drawn into, one after another: the surface is made
/// once and reused, so drawing a frame allocates no image memory.
class Raster {
 public:
  Raster(int width, int height);
  ~Raster();
  Raster(const Raster&) = delete;
  Raster& operator=(const Raster&) = delete;

  /// Clear to kBackground and draw `f`: its lines, then its markers (filled circles), then its
  /// labels in their corners (its reveals are not drawn: they need the header). In a
  /// perspective view the lines and markers are drawn from the farthest to the nearest (a
  /// line at the mean depth of its points; at one depth lines first, then in their order).
  void draw(const Frame& f, const Projection& pr);

  /// Clear to kBackground and draw frame `f` of `header`: the header's static lines, the parts
  /// of its paths f reveals (each followed by its head), then f as above.
  void draw(const Animation& header, const Frame& f, const Projection& pr);

  /// Draw the static lines of `header` once, into a picture of their own: draw(header, ...)
  /// with this same header (the same object, unchanged since) then starts from a copy of that
  /// picture instead of drawing them again. The pixels are the same either way.
  void prepare_static(const Animation& header, const Projection& pr);

  int width() const { return width_; }
  int height() const { return height_; }
  /// The pixels, row after row from the top, 4 bytes each in memory order B, G, R, A (Cairo's
  /// ARGB32 on a little-endian machine, ffmpeg's "bgra"); rows are exactly 4 * width bytes.
  const unsigned char* data() const;
  /// Pixel (x, y) as 0xAARRGGBB.
  std::uint32_t pixel(int x, int y) const;

 private:
  void draw_frame(const Animation* header, const Frame& f, const Projection& pr);

  int width_, height_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  cairo_surface_t* static_ = nullptr;     // the static lines of static_of_, prepare_static()
  const Animation* static_of_ = nullptr;
  struct DepthItem {
    double depth;
    std::size_t index;
    bool marker;
  };
  std::vector<DepthItem> order_;  // a perspective frame's drawing order (memory reused)
};

}  // namespace anim
