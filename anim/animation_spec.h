#pragma once
/// Animation declarations of an experiment: the `<animation>` elements of a diagram file,
/// parsed (parse_animation), then resolved against the columns a run logs (resolve): every
/// quantity a scene draws becomes a column of the run or a constant.
///
///   <animation id="anim_5_3" kind="cobot" fps="30" speed="0.5" trail="1"/>
///   <animation id="anim_7_3" kind="cobot" l="l" phi="phi1_world phi2_world phi3_world"
///              reference="X_ref Y_ref theta_ref" l_ref="l_ref"/>
///   <animation id="anim_2_6" kind="arm" chain="fk" q="q" planned="p_ref"/>
///
/// Attributes of every animation
///   id      required; output file stem (letters, digits, '_', '-', '.'; unique per diagram)
///   kind    required; cobot (top view of the resizable robot) or arm (3-D view of a DH chain)
///   fps     frames per second of the video, > 0 (default 30)
///   speed   simulated seconds per second of video, > 0 (default 1)
///   trail   seconds of path drawn behind the robot (centre or TCP), > 0; default: all of it
///   size    "WxH" frame size in pixels, 16..7680 x 16..4320 (default 1280x720)
///
/// An entry below is a column name of the run or a constant ("0.2", "-pi/6", "7*pi/6");
/// a column name takes precedence. A list has one entry per wheel (or joint), or one entry
/// for all of them.
///
/// kind="cobot" (defaults fit the chapter 5-7 experiments; the first logged one is used)
///   X, Y, theta   centre and heading of the robot (default X, Y, theta)
///   l             the three wheel distances l_i (default E{i}[1], else l{i}, else l)
///   alpha         the three module angles alpha_i (default E{i}[2], else the prototype's
///                 -pi/6 pi/2 7*pi/6)
///   phi           the three steering angles phi_i (default phi{i}_world, else phi{i}), or
///                 "none": the run has no steering angles, the wheels are drawn as contact
///                 points only
///   phi_frame     world (default): phi is the world angle; body: phi is the body-frame angle
///                 phi_i^C that the steering encoders measure, drawn at theta + phi_i^C
///                 (SPEC 1: phi_i = theta + phi_i^C)
///   s             the arc length shown in the corner (default s, else s_hat; none if neither)
///   reference     "X_ref Y_ref theta_ref": the reference pose, drawn as the reference path
///                 and as a ghost outline, or "none" (default X_ref Y_ref theta_ref when
///                 logged, else X Y theta: the kinematic experiments follow their reference)
///   l_ref         the wheel distances of the ghost (default l_ref when logged, else l)
///   l_u           the unit constant of theta in R_3 = l_u theta [m/rad] (default 1)
/// kind="arm"
///   chain         id (dotted for a subsystem's block) of the DhChain whose table the arm is
///                 drawn with (default: a DhChain with id fk, else the first DhChain)
///   q             the joint values [rad, m]: a vector column's name (q gives q[1] .. q[n]) or
///                 n entries (default q)
///   planned       the planned TCP path: a vector column's name or three entries, or "none"
///                 (default p_ref when logged, else none)
///   tcp           the logged TCP position (checked against FK of q by the tests): a vector
///                 column's name or three entries, or "none" (default p when logged)
///   cuboid        a cuboid drawn as a wireframe (role cuboid_before): the name of a logged
///                 3 x 8 or 4 x 8 matrix of its corners as columns (NAME[r][c], row r = x, y,
///                 z, column c = corner P_0 .. P_7 as CuboidSource orders them: P_0..P_3 one
///                 face, P_4..P_7 the opposite one, P_i joined to P_i+4), or "none"
///                 (default P_s when logged)
///   cuboid_after  the same cuboid after it was moved (role cuboid_after), same form
///                 (default P_n when logged)
///   An arm animation with a cuboid on a diagram without a DhChain (and no chain or q
///   attribute) draws the cuboids, the base frame and the grid, and no arm.
///
/// Every problem is a engine::DiagramError at the element's file:line naming the animation id:
/// an unknown attribute (with the known ones), a malformed or out-of-range value, a column the
/// run does not log (with a did-you-mean), an arm animation on a run without joint angles.
///
/// The frames of a run from t0 to t1 number floor((t1 - t0) fps / speed) + 1; more than
/// kMaxFrames (20 minutes of video at 30 fps) is refused, naming the speed that
/// would fit: before the run when its duration is known (check_animations), else when the
/// animation is rendered.

#include <optional>
#include <string>
#include <vector>

#include "anim/scene.h"
#include "blocks/arm/kinematics.h"
#include "engine/infra/errors.h"
#include "engine/model/diagram.h"
#include "engine/running/row_writer.h"

namespace anim {

/// Most frames an animation may have: 20 minutes of video at 30 fps.
inline constexpr long long kMaxFrames = 36000;

/// One quantity a scene reads: a column of the run (index into the columns) or a constant.
struct Value {
  std::string text;  ///< as written (or the default)
  int column = -1;   ///< >= 0: a column of the run
  double constant = 0;
  double at(const engine::Log& log, long long row) const {
    return column >= 0 ? log.at(row, column) : constant;
  }
};

/// One <animation> element as written.
struct AnimationSpec {
  std::string id, kind;
  double fps = 30, speed = 1;
  std::optional<double> trail;  ///< seconds; absent: the whole path so far
  int width = 1280, height = 720;
  /// The attributes that name quantities (X, l, q, ...), as written; absent: the default.
  std::vector<std::pair<std::string, std::string>> entries;
  engine::SourceLoc loc;
  /// Attribute text or nullopt when absent.
  std::optional<std::string> entry(const std::string& name) const;
};

/// Every quantity of a cobot animation, resolved.
struct CobotInputs {
  Value X, Y, theta;
  Value l[3], alpha[3], phi[3];
  bool wheels = true;     ///< phi="none": no steering angles, no wheel segments
  bool phi_body = false;  ///< phi_frame="body": the world angle is theta + phi
  std::optional<Value> s;
  bool reference = false;
  Value X_ref, Y_ref, theta_ref;
  Value l_ref[3];
  double l_u = 1;
};

/// Every quantity of an arm animation, resolved.
struct ArmInputs {
  std::string chain;  ///< qualified id of the DhChain
  blocks::arm::DhTable table;
  std::vector<Value> q;  ///< one per joint
  std::optional<std::vector<Value>> planned, tcp;  ///< three each
  /// Corners of the cuboid before and after: 24 each, corner c's x, y, z at 3 c, 3 c + 1, 3 c + 2.
  std::optional<std::vector<Value>> cuboid, cuboid_after;
};

/// A declaration resolved against a run's columns.
struct ResolvedAnimation {
  AnimationSpec spec;
  std::optional<CobotInputs> cobot;
  std::optional<ArmInputs> arm;
};

/// Parse one <animation> element (attributes, fps, speed, trail, size); columns are not looked
/// at. Throws engine::DiagramError located at the element.
AnimationSpec parse_animation(const engine::ExtraElement& e);

/// Every <animation> of the diagram's extras, in file order; duplicate ids are an error.
std::vector<AnimationSpec> parse_animations(const engine::Diagram& d);

/// Resolve `spec` against the run's `columns` (t first); `d`: the diagram, where an arm
/// animation finds its DhChain (nullptr: no arm animation can be resolved). Throws one
/// engine::DiagramError listing every problem of this animation.
ResolvedAnimation resolve(const AnimationSpec& spec, const std::vector<std::string>& columns,
                          const engine::Diagram* d);

/// parse_animations + resolve of each; one engine::DiagramError listing every problem of all.
/// What `blocksim run` and `check` call before the run starts.
std::vector<ResolvedAnimation> check_animations(const engine::Diagram& d,
                                                const std::vector<std::string>& columns);

/// The same, for a run of `duration` seconds (its t_end: the run starts at 0) when known: an
/// animation of more than kMaxFrames frames is one more located problem.
std::vector<ResolvedAnimation> check_animations(const engine::Diagram& d,
                                                const std::vector<std::string>& columns,
                                                std::optional<double> duration);

/// The number of frames of a run from t0 to t1: floor((t1 - t0) fps / speed) + 1, the size of
/// frame_times() (1 for an empty or reversed range).
long long frame_count(double t0, double t1, double fps, double speed);

/// The problem of an animation of `spec` over a run from t0 to t1 with more than kMaxFrames
/// frames, located at the element: its frame count and the speed that fits; nullopt when it
/// fits.
std::optional<engine::Diagnostic> frame_count_problem(const AnimationSpec& spec, double t0,
                                                      double t1);

/// The frames a scene of `spec` draws over the rows of `log`: the first and last time and the
/// frame count. Throws std::invalid_argument when the log has no rows in memory, and (the
/// message of frame_count_problem) when the frames are more than kMaxFrames.
struct FrameSpan {
  double t0 = 0, t1 = 0;
  std::size_t frames = 0;
};
FrameSpan frame_span(const AnimationSpec& spec, const engine::Log& log);

/// The header of a scene of `spec`: its id, kind, fps, speed and size, the view of `view`
/// kind; bounds, lines and frames empty.
Animation animation_header(const AnimationSpec& spec, ViewKind view);

/// The frame times of a run from t0 to t1: t_k = t0 + k speed / fps, k = 0 .. floor((t1 - t0)
/// fps / speed) (a frame count off by rounding is kept: k stops where t_k would pass t1 by more
/// than 1e-9 of a frame).
std::vector<double> frame_times(double t0, double t1, double fps, double speed);

/// Linear interpolation in a log's rows by time (column 0, increasing; equal times keep the
/// later row). Not thread-safe across callers: each scene builder holds its own.
class Sampler {
 public:
  explicit Sampler(const engine::Log& log);
  /// Position for time t (clamped to the log's first and last time).
  void seek(double t);
  /// `v` at the time of the last seek.
  double operator()(const Value& v) const;
  const engine::Log& log() const { return log_; }

 private:
  const engine::Log& log_;
  long long row_ = 0;  ///< row at or before the time
  double w_ = 0;       ///< weight of row_ + 1
};

}  // namespace anim
