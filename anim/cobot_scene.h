#pragma once
/// The cobot animation (kind="cobot"): a top view of the resizable three-wheel robot in the
/// workspace frame, one Frame per frame time (anim/animation_spec.h frame_times).
///
/// The header holds the lines that do not move (static_lines) and the centre's whole path
/// (paths[0]); each frame, in metres (z = 0):
///   "body"       the outline through the three wheels' contact points (closed)
///   "module_i"   the radial slide from the centre to wheel i
///   "wheel_i"    wheel i as a segment of kWheelLength through its contact point along its
///                world steering angle phi_i; marker "contact_i" at the contact point
///   "centre"     marker at [X, Y]
///   "path"       the centre's path so far (the last `trail` seconds, or all of it): a reveal
///                of the header's path "path" (rows decimated to kMaxPathPoints), then [X, Y]
///   "reference"  the reference pose's path over the whole run (dashed; a static line)
///   "ghost"      the outline of the reference configuration at this time (dashed; a static
///                line when the reference pose and l_ref are constants)
///   a label "t = … s   s = … m" (s when the run logs it) in the top-left corner
/// The view is kTop, its bounds those of everything drawn in any frame plus a margin.

#include <array>

#include <Eigen/Core>

#include "anim/animation_spec.h"
#include "anim/scene.h"
#include "engine/running/row_writer.h"

namespace anim {

/// Length of a drawn wheel [m].
inline constexpr double kWheelLength = 0.06;

/// Wheel i's contact point at the pose (X, Y, theta) with distance l and module angle alpha:
/// the prototype's wheel operator r_i = L_i(R, E_i) with R = [X, Y, l_u theta], E_i = [l,
/// alpha] (blocks/cobot/wheel_geometry.h, eqs. (5.1), (5.2)). Every wheel and outline drawn
/// comes from this function.
Eigen::Vector2d wheel_contact(double X, double Y, double theta, double l, double alpha,
                              double l_u = 1.0);

/// The three contact points at the sampler's current time.
std::array<Eigen::Vector2d, 3> wheel_contacts(const CobotInputs& in, const Sampler& at);

/// The animation of a resolved cobot declaration over the rows of `log` (kept in memory), its
/// frames made when asked; the stream reads `log`, which must outlive it. Throws
/// std::invalid_argument when `a` is not a cobot animation, the log has no rows, or the run
/// has more than kMaxFrames frames (naming the speed that fits).
AnimationStream cobot_stream(const ResolvedAnimation& a, const engine::Log& log);

/// cobot_stream with every frame made (collect()).
Animation cobot_animation(const ResolvedAnimation& a, const engine::Log& log);

}  // namespace anim
