#include "blocks/nonlinear/saturation.h"

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "blocks/nonlinear/edge.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSaturationRegistration{
    {.type = "Saturation",
     .category = "nonlinear",
     .summary = "Limit the input to [lower, upper]",
     .ports = {},
     .params = {{"lower", "vector", "", "-", "lower limit (scalar or per element)", "-1",
                 "finite"},
                {"upper", "vector", "", "-", "upper limit, >= lower", "1", "finite, >= lower"}},
     .equation = "y = min(max(u, lower), upper)",
     .reference = "",
     .notes = "Memory 'region' (-1, 0, +1) switched at major steps only; zero crossings "
              "u - lower and u - upper locate the edges. Feeds through."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::VectorXd lower = p.require<Eigen::VectorXd>("lower");
      Eigen::VectorXd upper = p.require<Eigen::VectorXd>("upper");
      return std::make_unique<Saturation>(id, std::move(lower), std::move(upper));
    }};

Saturation::Saturation(std::string id, Eigen::VectorXd lower, Eigen::VectorXd upper)
    : Block(std::move(id), "Saturation"), lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() == 0)
    throw engine::ParameterError("lower", "expected a scalar or a vector");
  if (upper_.size() == 0)
    throw engine::ParameterError("upper", "expected a scalar or a vector");
  checks::finite("lower", Eigen::MatrixXd(lower_));
  checks::finite("upper", Eigen::MatrixXd(upper_));
  if (lower_.size() != 1 && upper_.size() != 1 && lower_.size() != upper_.size())
    throw engine::ParameterError("upper", "expected as many elements as lower (" +
                                              std::to_string(lower_.size()) + "), got " +
                                              std::to_string(upper_.size()));
  const Eigen::Index n = std::max(lower_.size(), upper_.size());
  for (Eigen::Index i = 0; i < n; ++i)
    if (lo(i) > hi(i))
      throw engine::ParameterError("lower",
                                   "expected lower <= upper, got lower = " + checks::num(lo(i)) +
                                       " > upper = " + checks::num(hi(i)));
  in_ = declare_input("in", engine::Shape::inherited(), "", "u");
  out_ = declare_output("out", engine::Shape::inherited(), &Saturation::calc_y, {in_}, "", "y",
                        "as in");
  region_ = declare_mode("region", engine::SizeRule::like(in_), 0.0);
  lower_zc_ = declare_zero_crossing("lower", engine::SizeRule::like(in_));
  upper_zc_ = declare_zero_crossing("upper", engine::SizeRule::like(in_));
}

void Saturation::infer_sizes(engine::SizeContext& ctx) const {
  const engine::Shape u = ctx.input(in_);
  if (!u.known())
    return;
  ctx.set_output(out_, u);
  const Eigen::Index n = std::max(lower_.size(), upper_.size());
  if (n > 1 && u.size() != n)
    ctx.fail("lower/upper have " + std::to_string(n) + " elements but input 'in' has " +
             std::to_string(u.size()));
}

engine::Kernel Saturation::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kSaturation;  // reads the region memory (the block's first mode)
  k.p0 = lower_.data();
  k.n0 = static_cast<int>(lower_.size());
  k.p1 = upper_.data();
  k.n1 = static_cast<int>(upper_.size());
  return k;
}

void Saturation::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // lo, hi or u by region
}

void Saturation::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  const auto u = ev.input(in_);
  const Eigen::Index n = u.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    g[i] = u[i] - lo(i);
    g[n + i] = u[i] - hi(i);
  }
}

bool Saturation::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const auto u = ev.input(in_);
  auto region = m.memory(region_);
  bool changed = false;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const int j = static_cast<int>(i);
    const int f_lo = ev.zero_crossing_fired(lower_zc_, j);
    const int f_hi = ev.zero_crossing_fired(upper_zc_, j);
    const double next = band_region(f_lo, f_hi, u[i], lo(i), hi(i));
    if (next != region[i]) {
      region[i] = next;
      changed = true;
    }
  }
  return changed;
}

bool Saturation::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                                 engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

std::string Saturation::nondifferentiable(const engine::Eval& ev) const {
  const auto u = ev.input(in_);
  const auto region = ev.memory(region_);
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const bool at_lo = u[i] == lo(i), at_hi = u[i] == hi(i);
    if (!at_lo && !at_hi)
      continue;
    const std::string what = u.size() == 1 ? "input" : "input element " + std::to_string(i + 1);
    const std::string limit =
        at_hi ? "upper limit " + checks::num(hi(i)) : "lower limit " + checks::num(lo(i));
    const std::string side =
        region[i] == 0.0 ? "the linear side (slope 1)" : "the saturated side (slope 0)";
    return what + " at the " + limit + ": " + side + " is taken";
  }
  return "";
}

}  // namespace blocks
