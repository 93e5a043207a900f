#pragma once
/// Blocks of a Denavit-Hartenberg chain (Doc B sections 2.4, 2.7; SPEC 8.2, 8.5, 8.6):
///
/// DhChain: forward kinematics of a chain of n links from a DH table (kinematics.h).
///   ^{i-1}_iT = T(theta_i) T(d_i) T(a_i) T(alpha_i)                 K-7, K-8 (EK-6, EK-7)
///   ^0_nT = ^0_1T ^1_2T ... ^{n-1}_nT                                K-9 (EK-5)
///   theta_i = direction_i q_i + theta_off_i (revolute), d_i = direction_i q_i + d_i (prismatic)
///
/// Input q: the joint values (KUKA axis values A_i). Outputs: the flange pose T = ^0_nT, its
/// position p (column 4 of T) and rotation R; with frames="true" every link frame ^0_iT,
/// with links="true" every link transform ^{i-1}_iT (for K-6), with jacobian="true" the
/// geometric Jacobian J = [dp/dq; omega/qdot]. Stateless; every output feeds through from q.
///
/// CartesianPointStorage: the taught start and end configurations (teach pendant) through FK
/// to the start and end TCP poses (Fig 2.14, SPEC 4.14). Constant: no inputs; outputs the
/// start and end positions, rotations and configurations.
///
/// InverseKinematics: damped least-squares Newton on position and orientation (kinematics.h
/// solve_ik), discrete with period T; warm-started from the previous sample's solution, which
/// it keeps as the discrete state "q" (initial value q0); joint limits respected. From the
/// target flange position p and rotation R to the solution q and its status [converged (1),
/// iterations, residual max(|e_p| m, |e_o| rad)]. A target that is not reached within
/// max_iterations (outside the workspace, beyond the joint limits) is a run-time error naming
/// the block and the time: never a silent answer.
/// Outputs feed through from p and R at the block's own sample hits.

#include <string>

#include "blocks/arm/kinematics.h"
#include "engine/model/block.h"

namespace blocks::arm {

class DhChain final : public engine::Block {
 public:
  struct Outputs {
    bool frames = false, links = false, jacobian = false;
  };
  DhChain(std::string id, DhTable table, Outputs extra);
  const DhTable& table() const { return table_; }

 private:
  void calc_T(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_p(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_frames(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_links(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_J(const engine::Eval& ev, engine::VectorRef y) const;

  DhTable table_;
  engine::InputPort q_;
};

class CartesianPointStorage final : public engine::Block {
 public:
  CartesianPointStorage(std::string id, const DhTable& table, const Eigen::VectorXd& q_start,
                        const Eigen::VectorXd& q_end);

 private:
  void calc_p_start(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_p_end(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_R_start(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_R_end(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_q_start(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_q_end(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd q_start_, q_end_;
  Eigen::Matrix4d T_start_, T_end_;
};

class InverseKinematics final : public engine::Block {
 public:
  InverseKinematics(std::string id, DhTable table, const Eigen::VectorXd& q0, IkOptions options,
                    double period);
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;

 private:
  void calc_q(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_status(const engine::Eval& ev, engine::VectorRef y) const;
  IkResult solve(const engine::Eval& ev) const;

  DhTable table_;
  IkOptions options_;
  engine::InputPort p_, R_;
  engine::OutputPort q_out_, status_out_;
  engine::DiscreteSlot q_prev_;
};

}  // namespace blocks::arm
