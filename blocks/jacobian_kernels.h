#pragma once
/// Exact local Jacobians of the kernel descriptors (engine/model/kernel.h), shared by every
/// block whose output (or ẋ) is a kernel: the derivative of what run_kernel() computes on the
/// same descriptor at the point `ev` shows, written through a JacobianSink
/// (engine/model/jacobian.h). A block that computes an output with run_kernel(kernel(o), ...)
/// declares its Jacobian by calling kernel_jacobian(kernel(o), ev, ny, J).

#include <Eigen/Core>

#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/kernel.h"

namespace blocks {

/// ∂y/∂(inputs, x, xd) of `k` evaluated at `ev` with `ny` result elements. Returns false for
/// KernelOp::kNone (nothing to differentiate: the block's own calc function) and true
/// otherwise. kSaturation differentiates in the region its memory holds (0: slope 1, else 0);
/// kExpr by forward-mode automatic differentiation of the tape (engine/model/expr_taylor.h),
/// one pass per variable; the tape must have a derivative rule for every function it calls.
bool kernel_jacobian(const engine::Kernel& k, const engine::Eval& ev, int ny,
                     engine::JacobianSink& J);

/// The non-zero entries of a constant matrix M as ∂y/∂u (port p), ∂y/∂x or ∂y/∂xd: row r of
/// M is result element r, column c element c of the variable.
inline void write_input(engine::JacobianSink& J, const Eigen::MatrixXd& M, engine::InputPort p) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      if (M(r, c) != 0.0)
        J.input(static_cast<int>(r), p, static_cast<int>(c), M(r, c));
}
inline void write_state(engine::JacobianSink& J, const Eigen::MatrixXd& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      if (M(r, c) != 0.0)
        J.state(static_cast<int>(r), static_cast<int>(c), M(r, c));
}
inline void write_discrete_state(engine::JacobianSink& J, const Eigen::MatrixXd& M) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    for (Eigen::Index r = 0; r < M.rows(); ++r)
      if (M(r, c) != 0.0)
        J.discrete_state(static_cast<int>(r), static_cast<int>(c), M(r, c));
}

}  // namespace blocks
