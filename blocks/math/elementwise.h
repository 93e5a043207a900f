#pragma once
/// Size rule shared by the element-wise blocks (Sum, Product, MinMax, Atan2): every input is
/// a scalar or has one common shape, which the output takes (scalar expansion, as Simulink).

#include <string>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

/// Sets `out` to the common non-scalar input shape (scalar if every input is scalar) and
/// reports inputs whose shapes differ. Unknown inputs are waited for, except that on the
/// final pass known scalars alone decide (the unknown ones then resolve to scalars too).
inline void infer_elementwise(const engine::Block& b, engine::SizeContext& ctx,
                              engine::OutputPort out) {
  engine::Shape common = engine::Shape::inherited();
  int first = -1;
  bool all_known = true, any_known = false;
  for (int i = 0; i < ctx.num_inputs(); ++i) {
    const engine::Shape s = ctx.input(engine::InputPort{i});
    if (!s.known()) {
      all_known = false;
      continue;
    }
    any_known = true;
    if (s.is_scalar())
      continue;
    if (!common.known()) {
      common = s;
      first = i;
    } else if (!(s == common)) {
      ctx.fail("input '" + b.inputs()[i].name + "' has size " + s.str() + " but '" +
               b.inputs()[first].name + "' has size " + common.str() +
               " (element-wise inputs must have equal sizes or be scalars)");
    }
  }
  if (common.known())
    ctx.set_output(out, common);
  else if (all_known || (ctx.final_pass() && any_known))
    ctx.set_output(out, engine::Shape::scalar());
}

/// Element k of an element-wise operand: a scalar input is expanded.
inline double expand(const engine::ConstVectorRef& u, Eigen::Index k) {
  return u.size() == 1 ? u[0] : u[k];
}

}  // namespace blocks
