#pragma once
// The interactive viewer of an animation: one HTML page that plays the frames with three.js
// (WebGL), with a play/pause button, a time slider and the time; the perspective view turns
// and zooms with the mouse (three.js' OrbitControls), the top view is an orthographic camera
// looking down the world's z axis that pans and zooms.
//
//   anim::write_viewer(animation, "out/cobot.html");
//
// writes out/cobot.html and, beside it, three.min.js (and OrbitControls.js when the three.js
// installation has it) copied from Debian's libjs-three (/usr/share/javascript/three): the page
// loads nothing else, so it works offline and from a file:// URL. The frames are in the page
// as JSON (<script type="application/json" id="blocksim-animation">).
//
// The page reads URL parameters: ?t=SECONDS (or ?frame=K) shows the frame nearest that
// simulated time, ?play=1 starts playing, ?ui=0 hides the controls and the corner labels (a
// clean picture for slides). Scripts reach it through window.blocksimViewer: frameCount,
// frame(), setFrame(k), setTime(t), play(), pause(), playing(), project(x, y, z) (a world
// point to the canvas' CSS pixels) and ready (true once the first frame is drawn).
//
// The static lines are drawn in every frame; each path is written once and each frame reveals
// part of it (anim/scene.h). Every primitive of a frame is matched to the one of the same role (and the same rank among
// those of that role) in the other frames, and drawn by one three.js object whose positions are
// updated in place from frame to frame; a primitive missing from a frame is hidden there. Its
// colour follows the frame; width, dash and radius are those of its first appearance. Marker
// radii and line widths are pixels at a 720-pixel-high picture (anim/scene.h); WebGL draws
// lines one pixel wide whatever the width.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>

#include "anim/scene.h"

namespace anim {

/// Largest viewer page write_viewer() and standalone_viewer_html() write by default.
inline constexpr std::size_t kMaxViewerBytes = std::size_t{64} << 20;  // 64 MiB

struct ViewerOptions {
  // Where three.js is installed: three.min.js (or build/three.min.js) and, optionally,
  // examples/js/controls/OrbitControls.js below it.
  std::filesystem::path three_dir = "/usr/share/javascript/three";
  // A page that would be larger is refused (std::invalid_argument naming the animation, its
  // frames and the speed that would fit), before anything is written.
  std::size_t max_bytes = kMaxViewerBytes;
  // Empty: write_viewer copies three.js beside the page. Otherwise the page loads three.min.js
  // (and OrbitControls.js) from this relative URL prefix ("../": the folder above the page) and
  // write_viewer copies nothing: copy_three puts one copy there for many pages.
  std::string three_url;
};

// The animation as the page's JSON: {"id", "kind", "fps", "speed", "width", "height",
// "view": {"kind": "top"|"perspective", "lo", "hi", "eye", "target"},
// "static": [{"role", "color", "width", "dashed", "points": [x, y, z, ...]}...],  (written once,
// "paths": [{"role", "color", "width", "dashed", "points": [x, y, z, ...]}...],    drawn always)
// "lines": [{"role", "color", "width", "dashed", "max"}...],   (one per matched polyline; max =
// "markers": [{"role", "color", "radius"}...],                   its most points in a frame)
// "frames": [{"t", "lines": [[index, [x, y, z, ...], color]...],
//             "markers": [[index, x, y, z, color]...], "labels": [[corner, text]...],
//             "paths": [[index, first, count, x, y, z]...]}...]}.
// A frame's path entry shows the points [first, first + count) of that path, then the head
// (x, y, z): a trail is written once and each frame gives only how much of it it shows.
// A closed polyline's first point is repeated at its end. Coordinates are written with 7
// significant digits. Throws std::invalid_argument for an animation without frames, an fps or
// speed that is not positive, or a point that is not finite (naming the frame and the role).
std::string viewer_json(const Animation& a);

// The same with the frames of `frames`, made one at a time (Animation::frames is not read).
// Throws anim::Interrupted when `stop` becomes true (checked before each frame), and
// std::invalid_argument (naming the speed that would fit) when the JSON would pass max_bytes.
std::string viewer_json(const Animation& header, FrameSource& frames,
                        const std::atomic<bool>* stop = nullptr,
                        std::size_t max_bytes = kMaxViewerBytes);

// The page, loading `three.min.js` (and `OrbitControls.js` when `orbit_controls`) from its own
// folder. Throws as viewer_json does.
std::string viewer_html(const Animation& a, bool orbit_controls);

// The page with three.js (and OrbitControls) inside it instead of beside it: one self-contained
// document, ~600 KB larger, for places that cannot hold a second file (a notebook's output cell,
// an iframe's srcdoc). Throws as write_viewer does when three.js is not installed.
std::string standalone_viewer_html(const Animation& a, const ViewerOptions& options = {});
std::string standalone_viewer_html(const Animation& header, FrameSource& frames,
                                   const ViewerOptions& options = {},
                                   const std::atomic<bool>* stop = nullptr);

// Writes three.js beside `path`, then the page to `path`, each through a temporary name renamed
// on success (no half-written file is left). Throws std::invalid_argument as viewer_json does,
// std::runtime_error when three.js is not installed (naming libjs-three), both before anything
// is written, and std::runtime_error when a file cannot be written.
void write_viewer(const Animation& a, const std::filesystem::path& path,
                  const ViewerOptions& options = {});

// The same with the frames of `frames`, made one at a time; with a `stop` that becomes true
// (checked before each frame) anim::Interrupted is thrown and nothing is written.
void write_viewer(const Animation& header, FrameSource& frames, const std::filesystem::path& path,
                  const ViewerOptions& options = {}, const std::atomic<bool>* stop = nullptr);
// Copies three.min.js (and OrbitControls.js when installed) from options.three_dir into `dir`,
// each through a temporary name: the scripts that pages written with a three_url load. Throws
// std::runtime_error when three.js is not installed or a file cannot be written.
void copy_three(const std::filesystem::path& dir, const ViewerOptions& options = {});

}  // namespace anim
