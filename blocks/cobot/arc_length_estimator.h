#pragma once
/// Arc-length estimator of Fig. 6.1/6.2: the reference point nearest the measured pose.
///
///   s^(1) = s^(0) + ( R_c^(1) - R_r(s^(0)) ) . T_r(s^(0))            eq. (6.1) = S-61
///
/// One step per sample (period, 1 ms by default): the estimate moves along the reference by
/// the projection of the position error on the reference tangent at the previous estimate.
/// On a straight line it reaches the foot of the perpendicular in one step; on a curve it is a
/// fixed-point iteration converging to the nearest point; when the robot is at rest it stops
/// at the foot point and stays there (the projection is zero) [SPEC 2.12, A.6].
///
/// The input is the measured pose R_c; s_hat is s^(1), the estimate at this sample, and
/// R_ref, T_ref, kN_ref are the reference at the estimate (the inputs of Fig. 6.5).
///
/// The reference path is the block's own (the attributes of WorkspaceReference: path, a, c,
/// x0, ..., so the estimator and the workspace reference describe the same path).
/// Discrete (sample time `period`, `offset`): discrete state [s^(0), primed]; at a hit the
/// outputs are computed from R_c now (they feed through from R_c, like Simulink's estimator
/// with its unit delay on s_hat) and held until the next hit; then s^(0) <- s^(1).
/// Initialisation: s^(0) = `s0` (SPEC [I]: 0, the start of the path); at the first hit
/// (6.1) is applied `init_iterations` + 1 times, so init_iterations > 0 starts from the
/// fixed point at rest of Appendix B ("iterate S-61 before the push starts").
/// The iteration and the reference at s_hat are computed once per evaluation (a cache read
/// by all four outputs).

#include <memory>
#include <string>
#include <vector>

#include "blocks/cobot/workspace_reference.h"
#include "engine/model/block.h"

namespace blocks {

class ArcLengthEstimator final : public engine::Block {
 public:
  /// Every field is given by the factory (the defaults are the datasheet's).
  struct Params {
    double period = 0.0;      ///< s
    double offset = 0.0;      ///< s
    double s0 = 0.0;          ///< m, estimate before the first sample
    int init_iterations = 0;  ///< extra S-61 iterations at the first sample
  };

  ArcLengthEstimator(std::string id, const Params& p, const WorkspaceReference::Params& path,
                     const engine::ExpressionScope* scope = nullptr);

  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  /// The reference path's check (WorkspaceReference::check_warnings: a user path's).
  std::vector<std::string> check_warnings() const override;

  /// One S-61 step from s_prev for the measured pose R_c.
  double step(double s_prev, const Eigen::Vector3d& R_c) const;

 private:
  struct Estimate {
    double s_hat = 0.0;    // s^(1)
    cobot::PathPoint ref;  // R_r, T_r, kappaN_r at s_hat
  };
  // s^(1) from the state and R_c, and the reference there: once per evaluation, for all outputs.
  void calc_estimate(const engine::Eval& ev, Estimate& e) const;
  void calc_s(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_T(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_kN(const engine::Eval& ev, engine::VectorRef y) const;

  Params p_;
  std::unique_ptr<WorkspaceReference> path_;  // evaluates R, T, kN at any s (a parameter)
  engine::InputPort R_c_;
  engine::OutputPort s_hat_;
  engine::DiscreteSlot x_;
  engine::CacheSlot<Estimate> estimate_;
};

}  // namespace blocks
