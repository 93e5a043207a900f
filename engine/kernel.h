#pragma once
/// Kernels: the behaviour of the common primitives as plain functions on the flat buffers, so
/// the execution plan (engine/plan.h) can run them through one switch instead of a
/// type-erased call per output. ONE SOURCE OF TRUTH: a primitive's generic calc function
/// calls run_kernel() with the same descriptor its kernel() returns, so the fast path and
/// the generic path execute the same code (tests/engine/plan_test.cpp checks them bit for bit
/// on random diagrams).
///
/// A descriptor only points at the block's own immutable parameters; everything it reads or
/// writes at run time comes in KernelArgs (the workspace's buffers).

#include <Eigen/Core>
#include <cstdint>

#include "engine/shape.h"

namespace engine {

enum class KernelOp : std::uint8_t {
  kNone,        ///< no kernel: the block's generic calc function
  kGain,        ///< i0: 0 scalar, 1 element-wise, 2 matrix; p0: k (column-major, i1 rows)
  kSum,         ///< p0: sign per input
  kProduct,     ///< idx: 1 = divide, per input
  kCopyInput,   ///< y = u0[i0 .. i0 + ny) (Demux part, ZeroOrderHold, Mux of one input)
  kMux,         ///< y = [u0; u1; ...]
  kSelector,    ///< y[j] = u0[idx[j] - 1]
  kSaturation,  ///< y = region < 0 ? lo : region > 0 ? hi : u; p0/n0 lo, p1/n1 hi
  kConstant,    ///< y = p0
  kState,       ///< y = own continuous state (Integrator)
  kDiscrete,    ///< y = own discrete state (UnitDelay)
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
};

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
    case KernelOp::kGain: {
      const double* u = in(0);
      const int nu = size(0);
      if (k.i0 == 0) {
        const double g = k.p0[0];
        for (int i = 0; i < ny; ++i) y[i] = g * u[i];  // y = k u
      } else if (k.i0 == 1) {
        if (nu == 1)
          for (int i = 0; i < ny; ++i) y[i] = k.p0[i] * u[0];  // y = k u[0]
        else
          for (int i = 0; i < ny; ++i) y[i] = k.p0[i] * u[i];  // y = k .* u
      } else {
        Eigen::Map<Eigen::VectorXd>(y, ny).noalias() =
            Eigen::Map<const Eigen::MatrixXd>(k.p0, k.i1, k.n0 / k.i1) *
            Eigen::Map<const Eigen::VectorXd>(u, nu);  // y = K u
      }
      break;
    }
    case KernelOp::kSum: {
      if (a.nin == 1) {
        y[0] = k.p0[0] * Eigen::Map<const Eigen::VectorXd>(in(0), size(0)).sum();
        break;
      }
      for (int j = 0; j < ny; ++j) y[j] = 0.0;
      for (int i = 0; i < a.nin; ++i) {
        const double* u = in(i);
        const double s = k.p0[i];
        if (size(i) == 1) {
          const double v = s * u[0];
          for (int j = 0; j < ny; ++j) y[j] += v;
        } else {
          for (int j = 0; j < ny; ++j) y[j] += s * u[j];
        }
      }
      break;
    }
    case KernelOp::kProduct: {
      if (a.nin == 1) {
        const double p = Eigen::Map<const Eigen::VectorXd>(in(0), size(0)).prod();
        y[0] = k.idx[0] ? 1.0 / p : p;
        break;
      }
      for (int j = 0; j < ny; ++j) y[j] = 1.0;
      for (int i = 0; i < a.nin; ++i) {
        const double* u = in(i);
        const bool scalar = size(i) == 1;
        for (int j = 0; j < ny; ++j) {
          const double v = scalar ? u[0] : u[j];
          y[j] = k.idx[i] ? y[j] / v : y[j] * v;
        }
      }
      break;
    }
    case KernelOp::kCopyInput: {
      const double* u = in(0) + k.i0;
      for (int j = 0; j < ny; ++j) y[j] = u[j];
      break;
    }
    case KernelOp::kMux: {
      int at = 0;
      for (int i = 0; i < a.nin; ++i) {
        const double* u = in(i);
        for (int j = 0; j < size(i); ++j) y[at + j] = u[j];
        at += size(i);
      }
      break;
    }
    case KernelOp::kSelector: {
      const double* u = in(0);
      for (int j = 0; j < ny; ++j) y[j] = u[k.idx[j] - 1];
      break;
    }
    case KernelOp::kSaturation: {
      const double* u = in(0);
      for (int j = 0; j < ny; ++j) {
        const double r = a.mem[j];
        y[j] = r < 0 ? k.p0[k.n0 == 1 ? 0 : j] : r > 0 ? k.p1[k.n1 == 1 ? 0 : j] : u[j];
      }
      break;
    }
    case KernelOp::kConstant:
      for (int j = 0; j < ny; ++j) y[j] = k.p0[j];
      break;
    case KernelOp::kState:
      for (int j = 0; j < ny; ++j) y[j] = a.x[j];
      break;
    case KernelOp::kDiscrete:
      for (int j = 0; j < ny; ++j) y[j] = a.xd[j];
      break;
  }
}

}  // namespace engine
