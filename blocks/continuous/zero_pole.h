#pragma once
/// ZeroPole: a SISO transfer function given by its zeros, poles and gain.
///
///   H(s) = k (s − z1)(s − z2)...(s − zm) / ((s − p1)(s − p2)...(s − pn)),   m <= n
///
/// zeros and poles are matrices: one column of real values, or rows [re im] (complex values,
/// each with its conjugate in the same list, so that H has real coefficients). The
/// polynomials are expanded (a conjugate pair as the real quadratic s² − 2 re s + re² + im²)
/// and realised in controllable canonical form, as scipy.signal.zpk2ss (zpk2tf, then tf2ss)
/// and MATLAB's zp2ss/tf2ss: with den = s^n + a1 s^(n−1) + ... + an and
/// num = b0 s^n + ... + bn,
///   A = [−a1 −a2 ... −an; I 0],  B = [1; 0; ...; 0],  C = [b1 − a1 b0, ..., bn − an b0],
///   D = b0 (= k when m = n, else 0).
/// State x (n, zero initially); out feeds through from in only when D != 0.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class ZeroPole final : public engine::Block {
 public:
  /// zeros, poles: n x 1 (real) or n x 2 ([re im] rows; an empty matrix: none); gain finite.
  ZeroPole(std::string id, const Eigen::MatrixXd& zeros, const Eigen::MatrixXd& poles, double gain);

  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  /// Exact: ∂y/∂x = C, ∂y/∂u = D; ∂ẋ/∂x = A, ∂ẋ/∂u = B.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  bool derivative_jacobian(const engine::Eval& ev, engine::JacobianSink& J) const override;

  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::MatrixXd& B() const { return B_; }
  const Eigen::MatrixXd& C() const { return C_; }
  double D() const { return D_; }
  /// Real coefficients of k·Π(s − z) and Π(s − p), descending powers of s.
  const Eigen::VectorXd& numerator() const { return num_; }
  const Eigen::VectorXd& denominator() const { return den_; }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;

  Eigen::VectorXd num_, den_;
  Eigen::MatrixXd A_, B_, C_;
  double D_ = 0.0;
  engine::InputPort in_;
  engine::StateSlot x_;
  bool has_state_ = false;
};

}  // namespace blocks
