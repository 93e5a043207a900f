#include "blocks/math/sum.h"

#include <cctype>

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "blocks/math/elementwise.h"
#include "blocks/math/port_names.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kSumRegistration{
    {.type = "Sum",
     .category = "math",
     .summary = "Add/subtract inputs element-wise, or sum the elements of one input",
     .ports = {{"in1..inN", "in", "inherited", "-", "u_i ('in' when N = 1)"}},
     .params = {{"signs", "string", "++", "-",
                 "one '+' or '-' per input ('|' ignored; N means N '+'); a single sign sums "
                 "the elements of its input",
                 ""},
                {"inputs", "int", "(from signs)", "-",
                 "number of inputs; checked against signs, or alone gives N '+'", "", ">= 1"}},
     .equation = "y = Σ_i s_i u_i (scalars expanded); one input: y = s Σ_k u[k]",
     .reference = "",
     .notes = "Stateless; out feeds through from every input."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      int n = -1;
      const std::string signs = operator_list_attribute(p, "signs", '+', n);
      return std::make_unique<Sum>(id, signs, n);
    }};

std::string operator_list_attribute(engine::Attributes& p, const char* name, char plus,
                                    int& inputs) {
  inputs = p.has("inputs") ? p.require<int>("inputs") : -1;
  if (inputs != -1)
    checks::count("inputs", inputs);
  // The documented default ("++", "**") is two inputs; a given `inputs` N makes it N copies:
  // a fallback computed from another parameter.
  const std::string fallback(inputs > 0 ? inputs : 2, plus);
  return p.get<std::string>(name, fallback);
}

std::string parse_operator_list(const std::string& param, const std::string& text,
                                const std::string& allowed) {
  std::string trimmed;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      trimmed += c;
  if (!trimmed.empty() && trimmed.find_first_not_of("0123456789") == std::string::npos) {
    const int n = checks::count(param, std::stoi(trimmed.substr(0, 5)));
    return std::string(n, allowed[0]);
  }
  std::string ops;
  for (char c : trimmed) {
    if (c == '|')
      continue;
    if (allowed.find(c) == std::string::npos)
      throw engine::ParameterError(param, "expected only '" + allowed +
                                              "' (and '|' spacers), got '" + std::string(1, c) +
                                              "' in '" + text + "'");
    ops += c;
  }
  if (ops.empty())
    throw engine::ParameterError(param,
                                 "expected at least one of '" + allowed + "', got '" + text + "'");
  return ops;
}

Sum::Sum(std::string id, const std::string& signs, int inputs) : Block(std::move(id), "Sum") {
  const std::string ops = parse_operator_list("signs", signs, "+-");
  if (inputs >= 0 && inputs != static_cast<int>(ops.size()))
    throw engine::ParameterError("signs", "expected " + std::to_string(inputs) +
                                              " signs (one per input), got " +
                                              std::to_string(ops.size()) + " in '" + signs + "'");
  for (std::size_t i = 0; i < ops.size(); ++i) {
    signs_.push_back(ops[i] == '+' ? 1.0 : -1.0);
    in_.push_back(
        declare_input(numbered_port("in", static_cast<int>(i), static_cast<int>(ops.size())),
                      engine::Shape::inherited(), "", "u_i ('in' when N = 1)"));
  }
  const engine::Shape out = in_.size() == 1 ? engine::Shape::scalar() : engine::Shape::inherited();
  out_ = declare_output("out", out, &Sum::calc_y, engine::Feedthrough(in_), "", "y",
                        "common shape / 1");
}

void Sum::infer_sizes(engine::SizeContext& ctx) const {
  if (in_.size() > 1)
    infer_elementwise(*this, ctx, out_);
}

engine::Kernel Sum::kernel(engine::OutputPort) const {
  engine::Kernel k;
  k.op = engine::KernelOp::kSum;
  k.p0 = signs_.data();
  k.n0 = static_cast<int>(signs_.size());
  return k;
}

void Sum::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y = sum_i s_i u_i (one input: ±Σ u[k])
}

bool Sum::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                          engine::JacobianSink& J) const {
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

}  // namespace blocks
