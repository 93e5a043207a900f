#pragma once
/// Kernels: the behaviour of the common primitives as plain functions on the flat buffers, so
/// the execution plan (engine/compiling/plan.h) can run them through one switch instead of a
/// type-erased call per output. ONE SOURCE OF TRUTH: a primitive's generic calc function
/// calls run_kernel() with the same descriptor its kernel() returns, so the fast path and
/// the generic path execute the same code (tests/engine/plan_test.cpp checks them bit for bit
/// on random diagrams).
///
/// A descriptor only points at the block's own immutable parameters; everything it reads or
/// writes at run time comes in KernelArgs (the workspace's buffers).

#include <cstdint>
#include <utility>

#include <Eigen/Core>

#include "engine/model/expr_tape.h"
#include "engine/model/shape.h"

namespace engine {

enum class KernelOp : std::uint8_t {
  kNone,        ///< no kernel: the block's generic calc function
  kGain,        ///< i0: 0 scalar, 1 element-wise, 2 matrix; p0: k (column-major, i1 rows)
  kSum,         ///< p0: sign per input
  kProduct,     ///< idx: 1 = divide, per input
  kCopyInput,   ///< y = u0[i0 + i1 ny .. + ny) (Demux part: i1 is the part of an equal split;
                ///< ZeroOrderHold, Mux of one input)
  kMux,         ///< y = [u0; u1; ...]
  kSelector,    ///< y[j] = u0[idx[j] - 1]
  kSaturation,  ///< y = region < 0 ? lo : region > 0 ? hi : u; p0/n0 lo, p1/n1 hi
  kConstant,    ///< y = p0
  kState,       ///< y = own continuous state (Integrator)
  kDiscrete,    ///< y = own discrete state (UnitDelay)
  kExpr,        ///< y = the results of *expr (Fcn); variable v: input idx[2v] element
                ///< idx[2v + 1], or t when idx[2v] < 0
};

/// What a block's output computes, as data (Block::kernel()).
struct Kernel {
  KernelOp op = KernelOp::kNone;
  const double* p0 = nullptr;
  int n0 = 0;
  const double* p1 = nullptr;
  int n1 = 0;
  const int* idx = nullptr;
  int i0 = 0, i1 = 0;
  const ExprTape* expr = nullptr;
};

/// The buffers one kernel call reads and writes.
struct KernelArgs {
  const double* signals = nullptr;  ///< base of the signal buffer
  const int* in_offset = nullptr;   ///< per input of the block: offset into signals
  const int* in_size = nullptr;     ///< per input: element count (or null: from in_shape)
  const Shape* in_shape = nullptr;  ///< per input: shape, when in_size is null
  int nin = 0;
  const double* x = nullptr;    ///< the block's continuous states
  const double* xd = nullptr;   ///< the block's discrete states
  const double* mem = nullptr;  ///< the block's memory
  double* y = nullptr;
  int ny = 0;
  double t = 0.0;  ///< time (kExpr)
};

/// The arithmetic of the kernels, one function per loop: run_kernel() (the generic path) and
/// the execution plan's specialised steps (engine/compiling/plan.h) both call these, so each primitive's
/// behaviour is written once. `su` is an input's stride: 1 element-wise, 0 a scalar broadcast.
namespace kernels {

/// y[j] = g u[j]
inline void scale(double* y, int n, double g, const double* u) {
  for (int j = 0; j < n; ++j) y[j] = g * u[j];
}
/// y[j] = k[j] u[j su]
inline void mul_ew(double* y, int n, const double* k, const double* u, int su) {
  for (int j = 0; j < n; ++j) y[j] = k[j] * u[j * su];
}
inline void copy(double* y, int n, const double* u) {
  for (int j = 0; j < n; ++j) y[j] = u[j];
}
/// y[j] = u[idx[j] - 1] (1-based indices)
inline void select(double* y, int n, const double* u, const int* idx) {
  for (int j = 0; j < n; ++j) y[j] = u[idx[j] - 1];
}
/// y[j] = lo, hi or u[j] by the region r[j] (< 0, > 0, 0); sl, sh: strides of lo and hi
inline void saturate(double* y, int n, const double* u, const double* r, const double* lo, int sl,
                     const double* hi, int sh) {
  for (int j = 0; j < n; ++j) y[j] = r[j] < 0 ? lo[j * sl] : r[j] > 0 ? hi[j * sh] : u[j];
}
/// y[j] = (..((0 + s_0 u_0[j su_0]) + s_1 u_1[j su_1]) ..) over m inputs, accumulated in a
/// register; in(i) gives input i's pointer and stride, sign(i) its sign (the output is never
/// one of its own inputs: that would be an algebraic loop).
template <class In, class Sign>
inline void weighted_sum(double* y, int n, int m, In&& in, Sign&& sign) {
  for (int j = 0; j < n; ++j) {
    double acc = 0.0;
    for (int i = 0; i < m; ++i) {
      const auto [u, su] = in(i);
      acc += sign(i) * u[j * su];
    }
    y[j] = acc;
  }
}
/// y[j] = (..((1 op_0 u_0[j su_0]) op_1 u_1[j su_1]) ..), op_i = / when divide(i), else *.
template <class In, class Divide>
inline void weighted_product(double* y, int n, int m, In&& in, Divide&& divide) {
  for (int j = 0; j < n; ++j) {
    double acc = 1.0;
    for (int i = 0; i < m; ++i) {
      const auto [u, su] = in(i);
      const double v = u[j * su];
      acc = divide(i) ? acc / v : acc * v;
    }
    y[j] = acc;
  }
}
/// Σ u[k] (Eigen's reduction order)
inline double sum_all(const double* u, int n) {
  return Eigen::Map<const Eigen::VectorXd>(u, n).sum();
}
/// Π u[k] (Eigen's reduction order)
inline double prod_all(const double* u, int n) {
  return Eigen::Map<const Eigen::VectorXd>(u, n).prod();
}
/// y = K u, K column-major with `rows` rows
inline void matvec(double* y, int n, const double* K, int rows, int nk, const double* u, int nu) {
  Eigen::Map<Eigen::VectorXd>(y, n).noalias() =
      Eigen::Map<const Eigen::MatrixXd>(K, rows, nk / rows) *
      Eigen::Map<const Eigen::VectorXd>(u, nu);
}

}  // namespace kernels

inline void run_kernel(const Kernel& k, const KernelArgs& a) {
  double* y = a.y;
  const int ny = a.ny;
  const auto in = [&a](int i) { return a.signals + a.in_offset[i]; };
  const auto size = [&a](int i) {
    return a.in_size ? a.in_size[i] : a.in_shape[i].rows * a.in_shape[i].cols;
  };
  switch (k.op) {
    case KernelOp::kNone:
      break;
    case KernelOp::kGain:
      if (k.i0 == 0)
        kernels::scale(y, ny, k.p0[0], in(0));  // y = k u
      else if (k.i0 == 1)
        kernels::mul_ew(y, ny, k.p0, in(0), size(0) == 1 ? 0 : 1);  // y = k .* u (or k u[0])
      else
        kernels::matvec(y, ny, k.p0, k.i1, k.n0, in(0), size(0));  // y = K u
      break;
    case KernelOp::kSum:
      if (a.nin == 1) {
        y[0] = k.p0[0] * kernels::sum_all(in(0), size(0));
        break;
      }
      kernels::weighted_sum(
          y, ny, a.nin, [&](int i) { return std::pair(in(i), size(i) == 1 ? 0 : 1); },
          [&](int i) { return k.p0[i]; });
      break;
    case KernelOp::kProduct:
      if (a.nin == 1) {
        const double p = kernels::prod_all(in(0), size(0));
        y[0] = k.idx[0] ? 1.0 / p : p;
        break;
      }
      kernels::weighted_product(
          y, ny, a.nin, [&](int i) { return std::pair(in(i), size(i) == 1 ? 0 : 1); },
          [&](int i) { return k.idx[i] != 0; });
      break;
    case KernelOp::kCopyInput:
      kernels::copy(y, ny, in(0) + k.i0 + k.i1 * ny);
      break;
    case KernelOp::kMux: {
      int at = 0;
      for (int i = 0; i < a.nin; ++i) {
        kernels::copy(y + at, size(i), in(i));
        at += size(i);
      }
      break;
    }
    case KernelOp::kSelector:
      kernels::select(y, ny, in(0), k.idx);
      break;
    case KernelOp::kSaturation:
      kernels::saturate(y, ny, in(0), a.mem, k.p0, k.n0 == 1 ? 0 : 1, k.p1, k.n1 == 1 ? 0 : 1);
      break;
    case KernelOp::kConstant:
      kernels::copy(y, ny, k.p0);
      break;
    case KernelOp::kState:
      kernels::copy(y, ny, a.x);
      break;
    case KernelOp::kDiscrete:
      kernels::copy(y, ny, a.xd);
      break;
    case KernelOp::kExpr:
      evaluate(
          *k.expr,
          [&](int v) { return k.idx[2 * v] < 0 ? a.t : in(k.idx[2 * v])[k.idx[2 * v + 1]]; }, y,
          ny);
      break;
  }
}

}  // namespace engine
