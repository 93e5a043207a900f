#pragma once
// A scene to draw: the primitives of one animation (anim/raster.h draws them to pixels,
// anim/html.h to a three.js page). World units are metres; each primitive's role names what it
// is ("wheel_1", "body", "path", "reference", "ghost", "link_3", "tcp", "trail", "grid",
// "base_x"), so tests and viewers can find it.
//
// An animation is a header (Animation: the view, the lines that do not move, the whole paths
// the frames reveal part of) and its frames. The frames are either in Animation::frames or made
// one at a time, when asked, by a FrameSource (AnimationStream): a video's memory then does not
// grow with its length.
#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <stdexcept>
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

/// The part of the path Animation::paths[path] a frame shows: its points [first, first + count),
/// then `head` (where the robot is now, between two logged rows).
struct PathReveal {
  std::size_t path = 0;
  std::size_t first = 0, count = 0;
  Eigen::Vector3d head = Eigen::Vector3d::Zero();
};

struct Frame {
  double t = 0;  // simulated time, s
  std::vector<Polyline> lines;
  std::vector<Marker> markers;
  std::vector<Label> labels;
  std::vector<PathReveal> reveals;  // parts of Animation::paths shown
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

/// Drawing order of a frame: the static lines, the revealed parts of the paths, the frame's own
/// lines, its markers, its labels.
struct Animation {
  std::string id, kind;  // kind: "cobot" or "arm"
  double fps = 30, speed = 1;  // frames per second of video; simulated seconds per video second
  int width = 1280, height = 720;
  View view;
  /// Drawn in every frame, under everything else: what does not move (the floor grid, the base
  /// frame, the reference or planned path, a constant ghost).
  std::vector<Polyline> static_lines;
  /// Whole paths (the centre's or the TCP's trail over the run) of which each frame shows a part
  /// (Frame::reveals).
  std::vector<Polyline> paths;
  /// The frames, when kept in memory (see FrameSource for frames made when asked).
  std::vector<Frame> frames;
};

/// Thrown by a render or a writer whose stop flag was set (anim/render.h RenderOptions::stop).
struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Frames made one at a time, when asked (a scene builder holds the run's log and builds frame
/// k from it), so that a writer holds one frame at a time.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The number of frames.
  virtual std::size_t size() const = 0;
  /// Frame k (0 <= k < size()) into `out`, reusing the memory of its vectors: a source that
  /// fills the same Frame again allocates nothing once the vectors have grown.
  virtual void frame(std::size_t k, Frame& out) = 0;
};

/// The frames kept in Animation::frames, as a source.
class StoredFrames final : public FrameSource {
 public:
  explicit StoredFrames(const std::vector<Frame>& frames) : frames_(frames) {}
  std::size_t size() const override { return frames_.size(); }
  void frame(std::size_t k, Frame& out) override { out = frames_.at(k); }

 private:
  const std::vector<Frame>& frames_;
};

/// An animation whose frames are made when asked: the header (Animation without frames) and
/// the source of its frames.
struct AnimationStream {
  Animation header;
  std::unique_ptr<FrameSource> frames;
};

/// Every frame of `s` made and kept in the header's frames.
Animation collect(AnimationStream s);

/// Frame `f` of `a` as lines of its own: the static lines, the revealed parts of the paths
/// (with their heads), then f's lines, in drawing order; no reveals left.
Frame flattened(const Animation& a, const Frame& f);

}  // namespace anim
