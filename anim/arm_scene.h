#pragma once
/// The arm animation (kind="arm"): a 3-D view of a DH chain, one Frame per frame time
/// (anim/animation_spec.h frame_times), from the logged joint values and the DH table of the
/// experiment's DhChain block.
///
/// Each frame holds, in metres (base frame):
///   "link_i"     the segment from the origin of frame i-1 to that of frame i (i = 1 .. n)
///   "joint_i"    marker at the origin of frame i-1 (joint i's axis passes through it)
///   "tcp"        marker at the flange, the origin of frame n: FK of q (blocks/arm forward)
///   "trail"      the TCP's path so far (the last `trail` seconds, or all of it)
///   "planned"    the planned TCP path over the whole run (dashed), when the run logs it
///   "base_x", "base_y", "base_z"   the base frame's axes (red, green, blue)
///   "grid"       the floor grid at z = 0 (one polyline per grid line)
///   a label "t = … s" in the top-left corner
/// The view is kPerspective: its bounds those of everything drawn, the camera looking at
/// their centre from the front right, above.

#include <vector>

#include <Eigen/Core>

#include "anim/animation_spec.h"
#include "anim/scene.h"
#include "blocks/arm/kinematics.h"
#include "engine/running/row_writer.h"

namespace anim {

/// The origins of the base frame and of every link frame ^0_iT, i = 1 .. n (n + 1 points):
/// blocks::arm::forward with its frames. The last one is the TCP (flange) position.
std::vector<Eigen::Vector3d> joint_positions(const blocks::arm::DhTable& table,
                                             const Eigen::VectorXd& q);

/// The animation of a resolved arm declaration over the rows of `log` (kept in memory).
/// Throws std::invalid_argument when `a` is not an arm animation or the log has no rows.
Animation arm_animation(const ResolvedAnimation& a, const engine::Log& log);

}  // namespace anim
