#pragma once
/// StateSpace and TransferFcn: linear time-invariant systems.
///
///   ẋ = A x + B u
///   y = C x + D u
///
/// Input u has m elements (columns of B), output y has p (rows of C).
///
/// State x (n, initial x0, zero by default). out feeds through from in only when D has a
/// non-zero entry. StateSpace checks A n x n, B n x m, C p x n, D p x m; a scalar D = 0 means
/// zeros(p, m). A bracket row literal reads as a column (engine/loading/expression.h), so a column of
/// n entries given for C (n > 1) is read as the 1 x n row it must be, and likewise a column
/// for B when n = 1 and for D when p = 1.
///
/// TransferFcn(num, den), descending powers of s, proper (len num <= len den), den[0] ≠ 0, is
/// realised in controllable canonical form (as MATLAB's tf2ss), with den normalised so that
/// den = s^n + a1 s^(n−1) + ... + an and num padded to b0 s^n + ... + bn:
///   A = [−a1 −a2 ... −an; I 0],  B = [1; 0; ...; 0],  C = [b1 − a1 b0, ..., bn − an b0],
///   D = b0 (non-zero only when biproper, hence feedthrough only then). SISO.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class LinearSystem : public engine::Block {
 public:
  struct Matrices {
    Eigen::MatrixXd A, B, C, D;
    Eigen::VectorXd x0;
  };

  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  /// Exact: ∂y/∂x = C, ∂y/∂u = D; ∂ẋ/∂x = A, ∂ẋ/∂u = B.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }

 protected:
  /// Matrices already checked for consistent sizes (n = 0 states allowed: a pure gain).
  LinearSystem(std::string id, std::string type, Matrices m);

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::MatrixXd A_, B_, C_, D_;
  engine::InputPort in_;
  engine::StateSlot x_;
  bool has_state_ = false;
};

class StateSpace final : public LinearSystem {
 public:
  /// x0: n initial states; empty or a single element is broadcast.
  StateSpace(std::string id, Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
             Eigen::MatrixXd D, Eigen::VectorXd x0);
};

class TransferFcn final : public LinearSystem {
 public:
  /// num, den: coefficients in descending powers of s. Zero initial state.
  TransferFcn(std::string id, const Eigen::VectorXd& num, const Eigen::VectorXd& den);
};

/// A, B, C, D, x0 checked for finite values and consistent sizes (A n x n, B n x m, C p x n,
/// D p x m) and normalised as StateSpace reads them: a row literal where a row is meant, a
/// scalar D = 0 as zeros, an empty or scalar x0 broadcast to n. Shared by the discrete form.
LinearSystem::Matrices check_state_space(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                                         Eigen::MatrixXd D, Eigen::VectorXd x0);

}  // namespace blocks
