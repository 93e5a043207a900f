#include "blocks/math/vector_ops.h"

#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDotProductRegistration{
    {.type = "DotProduct",
     .category = "math",
     .summary = "Inner product of two vectors",
     .ports = {},
     .params = {},
     .equation = "y = Σ_k a[k] b[k]",
     .reference = "",
     .notes = "Stateless; out feeds through from both inputs."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<DotProduct>(id);
    }};

const engine::BlockRegistration kCrossProductRegistration{
    {.type = "CrossProduct",
     .category = "math",
     .summary = "Cross product: planar (2-D, scalar) or spatial (3-D)",
     .ports = {},
     .params = {},
     .equation = "2-D: y = a_x b_y - a_y b_x; 3-D: y = a x b",
     .reference = "",
     .notes = "Stateless; out feeds through from both inputs."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<CrossProduct>(id);
    }};

const engine::BlockRegistration kNormRegistration{
    {.type = "Norm",
     .category = "math",
     .summary = "Euclidean norm",
     .ports = {},
     .params = {},
     .equation = "y = sqrt(Σ_k u[k]^2)",
     .reference = "",
     .notes = "Stateless; out feeds through."},
    [](const std::string& id, engine::Attributes&) -> std::unique_ptr<engine::Block> {
      return std::make_unique<Norm>(id);
    }};
namespace {

// Both inputs known and of different sizes: report it.
bool sizes_differ(engine::SizeContext& ctx, engine::InputPort a, engine::InputPort b) {
  const engine::Shape sa = ctx.input(a), sb = ctx.input(b);
  if (sa.known() && sb.known() && sa.size() != sb.size()) {
    ctx.fail("inputs 'in1' and 'in2' must have the same size, got " + sa.str() + " and " +
             sb.str());
    return true;
  }
  return false;
}

}  // namespace

DotProduct::DotProduct(std::string id) : Block(std::move(id), "DotProduct") {
  a_ = declare_input("in1", engine::Shape::inherited(), "", "a", "n");
  b_ = declare_input("in2", engine::Shape::inherited(), "", "b", "n");
  declare_output("out", engine::Shape::scalar(), &DotProduct::calc_y, {a_, b_}, "", "a . b");
}

void DotProduct::infer_sizes(engine::SizeContext& ctx) const {
  sizes_differ(ctx, a_, b_);
}

void DotProduct::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(a_).dot(ev.input(b_));  // a · b
}

CrossProduct::CrossProduct(std::string id) : Block(std::move(id), "CrossProduct") {
  a_ = declare_input("in1", engine::Shape::inherited(), "", "a", "2 or 3");
  b_ = declare_input("in2", engine::Shape::inherited(), "", "b", "as in1");
  out_ = declare_output("out", engine::Shape::inherited(), &CrossProduct::calc_y, {a_, b_}, "",
                        "a x b", "1 or 3");
}

void CrossProduct::infer_sizes(engine::SizeContext& ctx) const {
  if (sizes_differ(ctx, a_, b_))
    return;
  const engine::Shape s = ctx.input(a_).known() ? ctx.input(a_) : ctx.input(b_);
  if (!s.known())
    return;
  if (s.size() == 2)
    ctx.set_output(out_, engine::Shape::scalar());
  else if (s.size() == 3)
    ctx.set_output(out_, engine::Shape::vector(3));
  else
    ctx.fail("inputs must be 2- or 3-vectors, got size " + s.str());
}

void CrossProduct::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto a = ev.input(a_);
  const auto b = ev.input(b_);
  if (a.size() == 2) {
    y[0] = a[0] * b[1] - a[1] * b[0];  // planar a × b (z component)
  } else {
    y[0] = a[1] * b[2] - a[2] * b[1];
    y[1] = a[2] * b[0] - a[0] * b[2];
    y[2] = a[0] * b[1] - a[1] * b[0];
  }
}

Norm::Norm(std::string id) : Block(std::move(id), "Norm") {
  in_ = declare_input("in", engine::Shape::inherited(), "", "u");
  declare_output("out", engine::Shape::scalar(), &Norm::calc_y, {in_}, "", "|u|");
}

void Norm::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(in_).norm();  // sqrt(Σ u[k]²)
}

bool DotProduct::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                 engine::JacobianSink& J) const {
  const auto a = ev.input(a_);
  const auto b = ev.input(b_);
  for (Eigen::Index k = 0; k < a.size(); ++k) {
    J.input(0, a_, static_cast<int>(k), b[k]);
    J.input(0, b_, static_cast<int>(k), a[k]);
  }
  return true;
}

bool CrossProduct::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                                   engine::JacobianSink& J) const {
  const auto a = ev.input(a_);
  const auto b = ev.input(b_);
  // y_r = a_i b_j - a_j b_i for the pairs (i, j) of calc_y.
  const auto term = [&](int r, int i, int j) {
    J.input(r, a_, i, b[j]);
    J.input(r, b_, j, a[i]);
    J.input(r, a_, j, -b[i]);
    J.input(r, b_, i, -a[j]);
  };
  if (a.size() == 2) {
    term(0, 0, 1);
  } else {
    term(0, 1, 2);
    term(1, 2, 0);
    term(2, 0, 1);
  }
  return true;
}

bool Norm::output_jacobian(engine::OutputPort, const engine::Eval& ev,
                           engine::JacobianSink& J) const {
  const auto u = ev.input(in_);
  const double n = u.norm();
  if (n == 0.0)
    return true;  // no derivative at 0 (nondifferentiable says so): slope 0
  for (Eigen::Index k = 0; k < u.size(); ++k) J.input(0, in_, static_cast<int>(k), u[k] / n);
  return true;
}

std::string Norm::nondifferentiable(const engine::Eval& ev) const {
  if (ev.input(in_).norm() == 0.0)
    return "input is the zero vector, where the norm has no derivative: slope 0 is taken";
  return "";
}

}  // namespace blocks
