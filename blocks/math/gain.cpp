#include "blocks/math/gain.h"

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kGainRegistration{
    {.type = "Gain",
     .category = "math",
     .summary = "Scalar, element-wise (vector k) or matrix gain",
     .ports = {},
     .params = {{"k", "matrix", "", "-",
                 "scalar: y = k u; vector [a b c]: y = k .* u; r x c matrix [a b; c d]: y = K u",
                 "2", "finite"}},
     .equation = "y = k u | k .* u | K u",
     .reference = "",
     .notes = "Stateless; out feeds through from in."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Gain>(id, p.require<Eigen::MatrixXd>("k"));
    }};

// The port sizes for the three kinds of k (scalar, vector n, matrix r x c).
constexpr const char* kGainInSize = "inherited / n / c";
constexpr const char* kGainOutSize = "as in / n / r";

Gain::Gain(std::string id, Eigen::MatrixXd k) : Block(std::move(id), "Gain"), k_(std::move(k)) {
  if (k_.size() == 0)
    throw engine::ParameterError("k", "expected a scalar, vector or matrix");
  checks::finite("k", k_);
  const int r = static_cast<int>(k_.rows()), c = static_cast<int>(k_.cols());
  if (k_.size() == 1) {
    kind_ = Kind::kScalar;
    in_ = declare_input("in", engine::Shape::inherited(), "", "u", kGainInSize);
    out_ = declare_output("out", engine::Shape::inherited(), &Gain::calc_y, {in_}, "", "y",
                          kGainOutSize);
  } else if (c == 1) {
    kind_ = Kind::kElementwise;
    in_ = declare_input("in", engine::Shape::inherited(), "", "u", kGainInSize);
    out_ = declare_output("out", engine::Shape::vector(r), &Gain::calc_y, {in_}, "", "y",
                          kGainOutSize);
  } else {
    kind_ = Kind::kMatrix;
    in_ = declare_input("in", engine::Shape::vector(c), "", "u", kGainInSize);
    out_ = declare_output("out", engine::Shape::vector(r), &Gain::calc_y, {in_}, "", "y",
                          kGainOutSize);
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

bool Gain::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                           engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

}  // namespace blocks
