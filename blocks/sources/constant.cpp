#include "blocks/sources/constant.h"

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kConstantRegistration{
    {.type = "Constant",
     .category = "sources",
     .summary = "Constant scalar, vector or matrix",
     .params = {{"value", "matrix", "", "-", "scalar, vector [a b c] or matrix [a b; c d]",
                 "[1 2 3]", "finite"}},
     .equation = "y = value",
     .reference = "",
     .notes = "Stateless; constant sample time (computed once before the run)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Constant>(id, p.require<Eigen::MatrixXd>("value"));
    }};

Constant::Constant(std::string id, Eigen::MatrixXd value)
    : Block(std::move(id), "Constant"), value_(std::move(value)) {
  if (value_.size() == 0)
    throw engine::ParameterError("value", "expected a non-empty scalar, vector or matrix");
  checks::finite("value", value_);
  const int r = static_cast<int>(value_.rows()), c = static_cast<int>(value_.cols());
  declare_output("out", engine::Shape::matrix(r, c), &Constant::calc_y, engine::kNoFeedthrough,
                 "-", "the constant", "shape of value");
  set_sample_time(engine::SampleTime::constant());
}

engine::Kernel Constant::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kConstant;
  k.p0 = value_.data();
  k.n0 = static_cast<int>(value_.size());
  return k;
}

void Constant::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(engine::OutputPort{0}), ev.kernel_args(y));  // y = value
}

bool Constant::output_jacobian(engine::OutputPort, const engine::Eval&,
                               engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks
