#include "blocks/math/vector_ops.h"

#include "engine/model/eval.h"

namespace blocks {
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
  a_ = declare_input("in1", engine::Shape::inherited());
  b_ = declare_input("in2", engine::Shape::inherited());
  declare_output("out", engine::Shape::scalar(), &DotProduct::calc_y, {a_, b_});
}

void DotProduct::infer_sizes(engine::SizeContext& ctx) const {
  sizes_differ(ctx, a_, b_);
}

void DotProduct::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(a_).dot(ev.input(b_));  // a · b
}

CrossProduct::CrossProduct(std::string id) : Block(std::move(id), "CrossProduct") {
  a_ = declare_input("in1", engine::Shape::inherited());
  b_ = declare_input("in2", engine::Shape::inherited());
  out_ = declare_output("out", engine::Shape::inherited(), &CrossProduct::calc_y, {a_, b_});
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
  in_ = declare_input("in", engine::Shape::inherited());
  declare_output("out", engine::Shape::scalar(), &Norm::calc_y, {in_});
}

void Norm::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.input(in_).norm();  // sqrt(Σ u[k]²)
}

}  // namespace blocks
