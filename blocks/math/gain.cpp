#include "blocks/math/gain.h"

#include "blocks/math/checks.h"
#include "engine/model/eval.h"

namespace blocks {

Gain::Gain(std::string id, Eigen::MatrixXd k) : Block(std::move(id), "Gain"), k_(std::move(k)) {
  if (k_.size() == 0)
    throw engine::ParameterError("k", "expected a scalar, vector or matrix");
  checks::finite("k", k_);
  const int r = static_cast<int>(k_.rows()), c = static_cast<int>(k_.cols());
  if (k_.size() == 1) {
    kind_ = Kind::kScalar;
    in_ = declare_input("in", engine::Shape::inherited());
    out_ = declare_output("out", engine::Shape::inherited(), &Gain::calc_y, {in_});
  } else if (c == 1) {
    kind_ = Kind::kElementwise;
    in_ = declare_input("in", engine::Shape::inherited());
    out_ = declare_output("out", engine::Shape::vector(r), &Gain::calc_y, {in_});
  } else {
    kind_ = Kind::kMatrix;
    in_ = declare_input("in", engine::Shape::vector(c));
    out_ = declare_output("out", engine::Shape::vector(r), &Gain::calc_y, {in_});
  }
}

void Gain::infer_sizes(engine::SizeContext& ctx) const {
  const engine::Shape u = ctx.input(in_);
  if (!u.known())
    return;
  if (kind_ == Kind::kScalar) {
    ctx.set_output(out_, u);
  } else if (kind_ == Kind::kElementwise && u.size() != 1 && u.size() != k_.rows()) {
    ctx.fail("element-wise gain k has " + std::to_string(k_.rows()) +
             " elements, so input 'in' must have " + std::to_string(k_.rows()) +
             " elements or be a scalar, got " + u.str());
  }
}

engine::Kernel Gain::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kGain;
  k.p0 = k_.data();
  k.n0 = static_cast<int>(k_.size());
  k.i0 = kind_ == Kind::kScalar ? 0 : kind_ == Kind::kElementwise ? 1 : 2;
  k.i1 = static_cast<int>(k_.rows());
  return k;
}

void Gain::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y = k u, k .* u or K u
}

}  // namespace blocks
