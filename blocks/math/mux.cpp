#include "blocks/math/mux.h"

#include <numeric>

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "blocks/math/port_names.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kMuxRegistration{
    {.type = "Mux",
     .category = "math",
     .summary = "Concatenate inputs into one vector",
     .ports = {{"in1..inN", "in", "widths[i] or inherited", "-", "u_i ('in' when N = 1)"}},
     .params = {{"widths", "vector", "(all inherited)", "-",
                 "width of each input, -1 = inherited; replaces inputs", ""},
                {"inputs", "int", "2", "-", "number of inputs (inherited widths)", "", ">= 1"}},
     .equation = "y = [u1; u2; ...; uN]",
     .reference = "",
     .notes = "Stateless; out feeds through. Matrix inputs are flattened column-major."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const int n = p.get<int>("inputs");
      if (!p.has("widths"))
        return std::make_unique<Mux>(id, std::vector<int>(checks::count("inputs", n), -1));
      const auto w = checks::integers("widths", p.require<Eigen::VectorXd>("widths"));
      if (p.has("inputs") && n != static_cast<int>(w.size()))
        throw engine::ParameterError("inputs", "expected " + std::to_string(w.size()) +
                                                   " (the number of widths), got " +
                                                   std::to_string(n));
      return std::make_unique<Mux>(id, w);
    }};

const engine::BlockRegistration kDemuxRegistration{
    {.type = "Demux",
     .category = "math",
     .summary = "Split a vector into parts",
     .ports = {{"out1..outN", "out", "widths[i] / size(in)/N", "-", "y_i ('out' when N = 1)"}},
     .params = {{"widths", "vector", "(equal split)", "-", "width of each output; replaces outputs",
                 ""},
                {"outputs", "int", "2", "-", "number of equal parts", "", ">= 1"}},
     .equation = "[y1; ...; yN] = u",
     .reference = "",
     .notes = "Stateless; every output feeds through. Widths must sum to the input size; an "
              "equal split needs a multiple of N."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const int n = p.get<int>("outputs");
      if (!p.has("widths"))
        return std::make_unique<Demux>(id, n);
      const auto w = checks::integers("widths", p.require<Eigen::VectorXd>("widths"));
      if (p.has("outputs") && n != static_cast<int>(w.size()))
        throw engine::ParameterError("outputs", "expected " + std::to_string(w.size()) +
                                                    " (the number of widths), got " +
                                                    std::to_string(n));
      return std::make_unique<Demux>(id, w);
    }};
namespace {

std::string list(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + std::to_string(v[i]);
  return s + "]";
}

}  // namespace

Mux::Mux(std::string id, std::vector<int> widths) : Block(std::move(id), "Mux") {
  const int n = checks::count("widths", static_cast<int>(widths.size()));
  bool all_known = true;
  for (int w : widths) {
    if (w < 1 && w != -1)
      throw engine::ParameterError("widths",
                                   "expected widths >= 1 (or -1: inherited), got " + list(widths));
    all_known = all_known && w > 0;
  }
  for (int i = 0; i < n; ++i) {
    const int w = widths[i];
    in_.push_back(declare_input(numbered_port("in", i, n),
                                w > 0 ? engine::Shape::vector(w) : engine::Shape::inherited(), "",
                                "u_i ('in' when N = 1)"));
  }
  const int total = std::accumulate(widths.begin(), widths.end(), 0);
  out_ =
      declare_output("out", all_known ? engine::Shape::vector(total) : engine::Shape::inherited(),
                     &Mux::calc_y, engine::Feedthrough::all(), "", "y", "sum of widths");
}

void Mux::infer_sizes(engine::SizeContext& ctx) const {
  int total = 0;
  for (auto p : in_) {
    const engine::Shape s = ctx.input(p);
    if (!s.known())
      return;
    total += s.size();
  }
  ctx.set_output(out_, engine::Shape::vector(total));
}

engine::Kernel Mux::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kMux;
  return k;
}

void Mux::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y = [u1; u2; ...]
}

Demux::Demux(std::string id, std::vector<int> widths)
    : Block(std::move(id), "Demux"), widths_(std::move(widths)) {
  const int n = checks::count("widths", static_cast<int>(widths_.size()));
  int at = 0;
  for (int w : widths_) {
    if (w < 1)
      throw engine::ParameterError("widths", "expected widths >= 1, got " + list(widths_));
    offset_.push_back(at);
    at += w;
  }
  declare_ports(n);
}

Demux::Demux(std::string id, int outputs) : Block(std::move(id), "Demux") {
  declare_ports(checks::count("outputs", outputs));
}

void Demux::declare_ports(int n) {
  in_ = declare_input("in", engine::Shape::inherited(), "", "u", "sum of widths / inherited");
  for (int k = 0; k < n; ++k) {
    const engine::Shape s =
        widths_.empty() ? engine::Shape::inherited() : engine::Shape::vector(widths_[k]);
    add_output(
        numbered_port("out", k, n), s,
        [k](const engine::Block& b, const engine::Eval& ev, engine::VectorRef y) {
          static_cast<const Demux&>(b).calc_part(k, ev, y);
        },
        engine::Feedthrough::all(), "", "y_i ('out' when N = 1)");
    out_.push_back(engine::OutputPort{k});
  }
}

void Demux::infer_sizes(engine::SizeContext& ctx) const {
  const engine::Shape u = ctx.input(in_);
  const int n = static_cast<int>(out_.size());
  if (!widths_.empty()) {
    const int total = std::accumulate(widths_.begin(), widths_.end(), 0);
    if (u.known() && u.size() != total)
      ctx.fail("widths " + list(widths_) + " sum to " + std::to_string(total) +
               " but input 'in' has " + std::to_string(u.size()) + " elements");
    else if (!u.known() && ctx.final_pass())
      ctx.set_input(in_, engine::Shape::vector(total));
    return;
  }
  if (!u.known())
    return;
  if (u.size() % n != 0) {
    ctx.fail("input 'in' has " + std::to_string(u.size()) + " elements, which do not split into " +
             std::to_string(n) + " equal outputs; give widths instead");
    return;
  }
  for (auto p : out_) ctx.set_output(p, engine::Shape::vector(u.size() / n));
}

engine::Kernel Demux::kernel(engine::OutputPort p) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kCopyInput;
  if (widths_.empty())
    k.i1 = p.index;  // equal parts: y = u[k ny ..], ny the compiled width of every part
  else
    k.i0 = offset_[p.index];  // y = u[offset_k ..]
  return k;
}

void Demux::calc_part(int k, const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(engine::OutputPort{k}), ev.kernel_args(y));
}

bool Mux::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                          engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

bool Demux::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                            engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

}  // namespace blocks
