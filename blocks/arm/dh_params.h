#pragma once
/// The parameters the DH-chain blocks share (DhChain, CartesianPointStorage,
/// InverseKinematics) and the angle unit (also JointMotor's): their documentation rows and how
/// a block type's factory reads them. Angles are radians inside; `angles="deg"` only changes
/// how the table and the joint parameters are written.

#include <string>

#include <Eigen/Core>

#include "blocks/arm/kinematics.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks::arm {

/// dh: n x 7 [a alpha d theta_off direction lower upper] or n x 5 (no limits).
const engine::ParamDoc& dh_param_doc();
/// joints: one letter R/P per row of dh; absent: every joint revolute.
const engine::ParamDoc& joints_param_doc();
/// angles: rad | deg.
const engine::ParamDoc& angles_param_doc();
/// The DH link transform and the chain product (the equation of every DH block).
extern const char* const kDhEquation;

/// The unit of the `angles` parameter: 1 (rad) or pi/180 (deg).
double angle_unit(engine::Attributes& p);
/// The DH table of `dh` and `joints`, angles (and revolute limits) scaled by `unit`.
DhTable read_dh_table(engine::Attributes& p, double unit);
/// Joint values written in the table's unit (angles for revolute joints) -> rad, m.
Eigen::VectorXd joint_values_in_rad(const DhTable& t, Eigen::VectorXd q, double unit);

}  // namespace blocks::arm
