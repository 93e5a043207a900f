#pragma once
/// Shared by the discrete blocks: checked sample time (period > 0, 0 <= offset < period),
/// checked x0, and the size rule "in/out fixed by a vector x0, else inherited from in".

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"
#include "engine/model/sample_time.h"

namespace blocks {

/// The parameters every discrete block documents alike (a function, not a global: the
/// registrations that use them are built at static initialisation).
inline engine::ParamDoc discrete_period_doc() {
  return {"period", "double", "", "s", "sample period T > 0", "0.1", "> 0"};
}
inline engine::ParamDoc discrete_offset_doc() {
  return {"offset", "double", "0", "s", "first hit, 0 <= offset < period", "",
          "0 <= offset < period"};
}
inline engine::ParamDoc discrete_x0_doc() {
  return {"x0", "vector", "0", "-", "initial state (a scalar is broadcast)", "", "finite"};
}

inline engine::SampleTime checked_sample_time(double period, double offset) {
  if (!(period > 0.0) || !std::isfinite(period))
    throw engine::ParameterError("period",
                                 "expected a finite period > 0 s, got " + checks::num(period));
  if (!(offset >= 0.0 && offset < period))
    throw engine::ParameterError("offset", "expected 0 <= offset < period (" + checks::num(period) +
                                               " s), got " + checks::num(offset));
  return engine::SampleTime::discrete(period, offset);
}

inline const Eigen::VectorXd& checked_x0(const Eigen::VectorXd& x0) {
  if (x0.size() == 0)
    throw engine::ParameterError("x0", "expected a scalar or a vector");
  checks::finite("x0", Eigen::MatrixXd(x0));
  return x0;
}

// Shape of in/out: fixed by a vector x0, else inherited from the input (scalar by default).
inline engine::Shape discrete_io_shape(const Eigen::VectorXd& x0) {
  return x0.size() > 1 ? engine::Shape::vector(static_cast<int>(x0.size()))
                       : engine::Shape::inherited();
}

inline void infer_like_input(engine::SizeContext& ctx, engine::InputPort in,
                             engine::OutputPort out) {
  engine::Shape s = ctx.input(in);
  if (!s.known() && ctx.final_pass())
    s = engine::Shape::scalar();
  if (s.known())
    ctx.set_output(out, s);
}

}  // namespace blocks
