#pragma once
/// DiscreteStateSpace: a linear discrete-time system.
///
///   x[k+1] = A x[k] + B u[k]
///   y[k]   = C x[k] + D u[k]
///
/// Input u has m elements (columns of B), output y has p (rows of C). Discrete state x (n,
/// initial x0, a scalar is broadcast). The checks are StateSpace's: A n x n, B n x m, C p x n,
/// D p x m, a scalar D = 0 means zeros(p, m); a row literal reads as a column, so a column
/// of n entries given for C (n > 1) is read as the 1 x n row it must be, and likewise a column
/// for B when n = 1 and for D when p = 1. out feeds through from in only when D has a non-zero
/// entry. Sample time (period, offset).

#include <memory>
#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class DiscreteStateSpace final : public engine::Block {
 public:
  DiscreteStateSpace(std::string id, Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                     Eigen::MatrixXd D, Eigen::VectorXd x0, double period, double offset);

  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  /// Exact: ∂y/∂x = C, ∂y/∂u = D; ∂x⁺/∂x = A, ∂x⁺/∂u = B.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool discrete_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;
  std::unique_ptr<engine::BlockScratch> make_scratch() const override;

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::MatrixXd A_, B_, C_, D_;
  engine::InputPort in_;
  engine::DiscreteSlot x_;
};

}  // namespace blocks
