#pragma once
/// The arm animation (kind="arm"): a 3-D view of a DH chain, one Frame per frame time
/// (anim/animation_spec.h frame_times), from the logged joint values and the DH table of the
/// experiment's DhChain block.
///
/// Each frame holds, in metres (base frame):
///   "link_i"     the segment from the origin of frame i-1 to that of frame i (i = 1 .. n)
///   "joint_i"    marker at the origin of frame i-1 (joint i's axis passes through it)
///   "tcp"        marker at the flange, the origin of frame n: FK of q (blocks/arm forward)
///   "trail"      the TCP's path so far (the last `trail` seconds, or all of it): a reveal of
///                the header's path "trail" (rows decimated to kMaxPathPoints), then the TCP
///   a label "t = … s" in the top-left corner
/// and the header's static lines:
///   "planned"    the planned TCP path over the whole run (dashed), when the run logs it
///   "base_x", "base_y", "base_z"   the base frame's axes (red, green, blue)
///   "grid"       the floor grid at z = 0 (one polyline per grid line)
/// The cuboids (attributes cuboid, cuboid_after), each as six polylines of one role: the faces
/// P_0 P_1 P_2 P_3 and P_4 P_5 P_6 P_7 (closed), then the edges P_i P_i+4, i = 0 .. 3:
///   "cuboid_before"   dashed grey
///   "cuboid_after"    solid red
/// static lines when their corners are the same in every row, else lines of each frame. An
/// animation without a DhChain (a cuboid on its own) has no links, joints, tcp or trail.
/// The view is kPerspective: its bounds those of everything drawn, the camera looking at
/// their centre from the front right, above.

#include <array>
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

/// The eight corners P_0 .. P_7 of a cuboid (ArmInputs::cuboid or cuboid_after) at the
/// sampler's current time. Every cuboid drawn comes from this function.
std::array<Eigen::Vector3d, 8> cuboid_corners(const std::vector<Value>& corners, const Sampler& at);

/// The animation of a resolved arm declaration over the rows of `log` (kept in memory), its
/// frames made when asked; the stream reads `log`, which must outlive it. Throws
/// std::invalid_argument when `a` is not an arm animation, the log has no rows, or the run has
/// more than kMaxFrames frames (naming the speed that fits).
AnimationStream arm_stream(const ResolvedAnimation& a, const engine::Log& log);

/// arm_stream with every frame made (collect()).
Animation arm_animation(const ResolvedAnimation& a, const engine::Log& log);

}  // namespace anim
