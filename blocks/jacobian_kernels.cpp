#include "blocks/jacobian_kernels.h"

#include "engine/model/expr_taylor.h"

namespace blocks {

bool kernel_jacobian(const engine::Kernel& k, const engine::Eval& ev, int ny,
                     engine::JacobianSink& J) {
  const engine::KernelArgs a = ev.kernel_args(engine::VectorRef(nullptr, 0));
  const int nin = a.nin;
  const auto port = [](int i) { return engine::InputPort{i}; };
  const auto size = [&](int i) { return ev.input_size(port(i)); };
  switch (k.op) {
    case engine::KernelOp::kNone:
      return false;
    case engine::KernelOp::kGain:
      if (k.i0 == 0) {  // y = k u
        for (int j = 0; j < ny; ++j) J.input(j, port(0), j, k.p0[0]);
      } else if (k.i0 == 1) {  // y = k .* u, or k u[0] for a scalar u
        const int su = size(0) == 1 ? 0 : 1;
        for (int j = 0; j < ny; ++j) J.input(j, port(0), j * su, k.p0[j]);
      } else {  // y = K u, K column-major with i1 rows
        const int rows = k.i1, cols = k.n0 / k.i1;
        for (int c = 0; c < cols; ++c)
          for (int r = 0; r < rows; ++r)
            if (k.p0[c * rows + r] != 0.0)
              J.input(r, port(0), c, k.p0[c * rows + r]);
      }
      return true;
    case engine::KernelOp::kSum:
      if (nin == 1) {  // y = s Σ u[k]
        for (int e = 0; e < size(0); ++e) J.input(0, port(0), e, k.p0[0]);
        return true;
      }
      for (int i = 0; i < nin; ++i) {  // y[j] = Σ_i s_i u_i[j] (scalars expanded)
        const int su = size(i) == 1 ? 0 : 1;
        for (int j = 0; j < ny; ++j) J.input(j, port(i), j * su, k.p0[i]);
      }
      return true;
    case engine::KernelOp::kProduct: {
      if (nin == 1) {  // y = Π u[k] (or 1 / Π): ∂/∂u[e] = Π_{l != e} u[l] (times -1/p²)
        const auto u = ev.input(port(0));
        const int n = size(0);
        double p = 1.0;
        for (int e = 0; e < n; ++e) p *= u[e];
        for (int e = 0; e < n; ++e) {
          double others = 1.0;
          for (int l = 0; l < n; ++l)
            if (l != e)
              others *= u[l];
          J.input(0, port(0), e, k.idx[0] ? -others / (p * p) : others);
        }
        return true;
      }
      // y[j] = Π_i u_i[j]^(±1): the factors other than i, times 1 or -1/u_i².
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nin; ++i) {
          double d = 1.0;
          for (int l = 0; l < nin; ++l) {
            if (l == i)
              continue;
            const double v = ev.input(port(l))[size(l) == 1 ? 0 : j];
            d = k.idx[l] ? d / v : d * v;
          }
          const int e = size(i) == 1 ? 0 : j;
          if (k.idx[i]) {
            const double v = ev.input(port(i))[e];
            d = -d / (v * v);
          }
          J.input(j, port(i), e, d);
        }
      return true;
    }
    case engine::KernelOp::kCopyInput:  // y = u0[i0 + i1 ny ..]
      for (int j = 0; j < ny; ++j) J.input(j, port(0), k.i0 + k.i1 * ny + j, 1.0);
      return true;
    case engine::KernelOp::kMux: {  // y = [u0; u1; ...]
      int at = 0;
      for (int i = 0; i < nin; ++i) {
        for (int e = 0; e < size(i); ++e) J.input(at + e, port(i), e, 1.0);
        at += size(i);
      }
      return true;
    }
    case engine::KernelOp::kSelector:  // y[j] = u[idx[j] - 1]
      for (int j = 0; j < ny; ++j) J.input(j, port(0), k.idx[j] - 1, 1.0);
      return true;
    case engine::KernelOp::kSaturation: {  // y = u inside (region 0), a limit outside
      const double* region = a.mem;
      for (int j = 0; j < ny; ++j)
        if (region[j] == 0.0)
          J.input(j, port(0), j, 1.0);
      return true;
    }
    case engine::KernelOp::kConstant:  // no inputs, no states
      return true;
    case engine::KernelOp::kState:  // y = x
      for (int j = 0; j < ny; ++j) J.state(j, j, 1.0);
      return true;
    case engine::KernelOp::kDiscrete:  // y = xd
      for (int j = 0; j < ny; ++j) J.discrete_state(j, j, 1.0);
      return true;
    case engine::KernelOp::kExpr: {
      // One forward pass per tape variable that is an input element (t is no variable here).
      using T = engine::Taylor<2>;
      const engine::ExprTape& tape = *k.expr;
      T r[engine::ExprTape::kMaxStack];
      for (int v = 0; v < tape.vars; ++v) {
        const int input = k.idx[2 * v];
        if (input < 0)
          continue;
        const auto var = [&](int w) {
          const int in = k.idx[2 * w];
          const double x = in < 0 ? ev.t() : ev.input(port(in))[k.idx[2 * w + 1]];
          return w == v ? T::variable(x) : T::constant(x);
        };
        engine::evaluate_taylor<2>(tape, var, r, tape.results);
        for (int j = 0; j < tape.results && j < ny; ++j)
          if (r[j].c[1] != 0.0)
            J.input(j, port(input), k.idx[2 * v + 1], r[j].c[1]);
      }
      return true;
    }
  }
  return false;
}

}  // namespace blocks
