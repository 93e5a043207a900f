#include "blocks/math/sum.h"

#include <cctype>

#include "blocks/math/checks.h"
#include "blocks/math/elementwise.h"
#include "blocks/math/port_names.h"
#include "engine/model/eval.h"

namespace blocks {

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
                      engine::Shape::inherited()));
  }
  const engine::Shape out = in_.size() == 1 ? engine::Shape::scalar() : engine::Shape::inherited();
  out_ = declare_output("out", out, &Sum::calc_y, engine::Feedthrough(in_));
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

}  // namespace blocks
