// Registry entries (documentation + XML factory) of the math blocks.

#include <memory>

#include "blocks/math/abs.h"
#include "blocks/math/atan2.h"
#include "blocks/math/checks.h"
#include "blocks/math/fcn.h"
#include "blocks/math/gain.h"
#include "blocks/math/min_max.h"
#include "blocks/math/mux.h"
#include "blocks/math/product.h"
#include "blocks/math/selector.h"
#include "blocks/math/sum.h"
#include "blocks/math/unwrap.h"
#include "blocks/math/vector_ops.h"
#include "blocks/register_all.h"

namespace blocks {
namespace {

using engine::Attributes;
using Made = std::unique_ptr<engine::Block>;

// Operator list of Sum/Product from `signs`/`ops` and/or `inputs` (N -> N copies of `plus`).
std::string op_list(Attributes& p, const char* name, char plus, int& inputs) {
  inputs = p.get<int>("inputs", -1);
  if (inputs != -1)
    checks::count("inputs", inputs);
  const std::string fallback(inputs > 0 ? inputs : 2, plus);
  return p.get<std::string>(name, fallback);
}

engine::PortDoc port(std::string name, std::string dir, std::string size, std::string what,
                     std::string unit = "-") {
  return {std::move(name), dir, std::move(size), std::move(unit), std::move(what)};
}

}  // namespace

void register_math(engine::Registry& r) {
  r.add(
      {.type = "Gain",
       .category = "math",
       .summary = "Scalar, element-wise (vector k) or matrix gain",
       .ports = {port("in", "in", "inherited / n / c", "u"),
                 port("out", "out", "as in / n / r", "y")},
       .params = {{"k", "matrix", "", "-",
                   "scalar: y = k u; vector [a b c]: y = k .* u; r x c matrix [a b; c d]: y = K u",
                   "2"}},
       .equation = "y = k u | k .* u | K u",
       .reference = "",
       .notes = "Stateless; out feeds through from in."},
      [](const std::string& id, Attributes& p) -> Made {
        return std::make_unique<Gain>(id, p.require<Eigen::MatrixXd>("k"));
      });

  r.add({.type = "Sum",
         .category = "math",
         .summary = "Add/subtract inputs element-wise, or sum the elements of one input",
         .ports = {port("in1..inN", "in", "inherited", "u_i ('in' when N = 1)"),
                   port("out", "out", "common shape / 1", "y")},
         .params = {{"signs", "string", "++", "-",
                     "one '+' or '-' per input ('|' ignored; N means N '+'); a single sign sums "
                     "the elements of its input",
                     ""},
                    {"inputs", "int", "from signs", "-",
                     "number of inputs; checked against signs, or alone gives N '+'", ""}},
         .equation = "y = Σ_i s_i u_i (scalars expanded); one input: y = s Σ_k u[k]",
         .reference = "",
         .notes = "Stateless; out feeds through from every input."},
        [](const std::string& id, Attributes& p) -> Made {
          int n = -1;
          const std::string signs = op_list(p, "signs", '+', n);
          return std::make_unique<Sum>(id, signs, n);
        });

  r.add({.type = "Product",
         .category = "math",
         .summary = "Multiply/divide inputs element-wise, or multiply the elements of one input",
         .ports = {port("in1..inN", "in", "inherited", "u_i ('in' when N = 1)"),
                   port("out", "out", "common shape / 1", "y")},
         .params = {{"ops", "string", "**", "-",
                     "one '*' or '/' per input ('|' ignored; N means N '*'); a single operator "
                     "multiplies the elements of its input",
                     ""},
                    {"inputs", "int", "from ops", "-",
                     "number of inputs; checked against ops, or alone gives N '*'", ""}},
         .equation = "y = u1 .* u2 ./ u3 ... (scalars expanded); one input: y = Π_k u[k]",
         .reference = "",
         .notes = "Stateless; out feeds through from every input. No matrix product (use Gain)."},
        [](const std::string& id, Attributes& p) -> Made {
          int n = -1;
          const std::string ops = op_list(p, "ops", '*', n);
          return std::make_unique<Product>(id, ops, n);
        });

  r.add({.type = "Fcn",
         .category = "math",
         .summary = "Scalar or vector expression of the inputs (muparser)",
         .ports = {port("in1..inN", "in", "inherited", "u_i ('in' when N = 1)"),
                   port("out", "out", "m (comma-separated expressions)", "y")},
         .params = {{"expr", "expr", "", "-",
                     "expression(s) over u1..uN, u1[k] (1-based elements), u/u[k] when N = 1, "
                     "t, diagram parameters; 'a, b' gives a 2-vector",
                     "sin(u1) + 2*u1"},
                    {"inputs", "int", "1", "-", "number of inputs", ""}},
         .equation = "y = f(u1, ..., uN, t)",
         .reference = "",
         .notes = "Stateless; out feeds through from every input. Compiled once; diagram "
                  "parameters are bound as constants when the block is built."},
        [](const std::string& id, Attributes& p) -> Made {
          const int n = p.get<int>("inputs", 1);
          return std::make_unique<Fcn>(id, n, p.require<std::string>("expr"), &p.scope());
        });

  r.add({.type = "Mux",
         .category = "math",
         .summary = "Concatenate inputs into one vector",
         .ports = {port("in1..inN", "in", "widths[i] or inherited", "u_i ('in' when N = 1)"),
                   port("out", "out", "sum of widths", "y")},
         .params = {{"widths", "vector", "all inherited", "-",
                     "width of each input, -1 = inherited; replaces inputs", ""},
                    {"inputs", "int", "2", "-", "number of inputs (inherited widths)", ""}},
         .equation = "y = [u1; u2; ...; uN]",
         .reference = "",
         .notes = "Stateless; out feeds through. Matrix inputs are flattened column-major."},
        [](const std::string& id, Attributes& p) -> Made {
          const int n = p.get<int>("inputs", -1);
          if (!p.has("widths"))
            return std::make_unique<Mux>(
                id, std::vector<int>(n == -1 ? 2 : checks::count("inputs", n), -1));
          const auto w = checks::integers("widths", p.require<Eigen::VectorXd>("widths"));
          if (n != -1 && n != static_cast<int>(w.size()))
            throw engine::ParameterError("inputs", "expected " + std::to_string(w.size()) +
                                                       " (the number of widths), got " +
                                                       std::to_string(n));
          return std::make_unique<Mux>(id, w);
        });

  r.add({.type = "Demux",
         .category = "math",
         .summary = "Split a vector into parts",
         .ports = {port("in", "in", "sum of widths / inherited", "u"),
                   port("out1..outN", "out", "widths[i] / size(in)/N", "y_i ('out' when N = 1)")},
         .params = {{"widths", "vector", "equal split", "-",
                     "width of each output; replaces outputs", ""},
                    {"outputs", "int", "2", "-", "number of equal parts", ""}},
         .equation = "[y1; ...; yN] = u",
         .reference = "",
         .notes = "Stateless; every output feeds through. Widths must sum to the input size; an "
                  "equal split needs a multiple of N."},
        [](const std::string& id, Attributes& p) -> Made {
          const int n = p.get<int>("outputs", -1);
          if (!p.has("widths"))
            return std::make_unique<Demux>(id, n == -1 ? 2 : n);
          const auto w = checks::integers("widths", p.require<Eigen::VectorXd>("widths"));
          if (n != -1 && n != static_cast<int>(w.size()))
            throw engine::ParameterError("outputs", "expected " + std::to_string(w.size()) +
                                                        " (the number of widths), got " +
                                                        std::to_string(n));
          return std::make_unique<Demux>(id, w);
        });

  r.add({.type = "Selector",
         .category = "math",
         .summary = "Pick elements by 1-based index",
         .ports = {port("in", "in", "inherited", "u"), port("out", "out", "len(indices)", "y")},
         .params = {{"indices", "vector", "", "-", "1-based indices into the input", "[2 1]"}},
         .equation = "y[j] = u[indices[j]]",
         .reference = "",
         .notes = "Stateless; out feeds through. Indices beyond the input size are an error."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<Selector>(
              id, checks::integers("indices", p.require<Eigen::VectorXd>("indices")));
        });

  r.add(
      {.type = "DotProduct",
       .category = "math",
       .summary = "Inner product of two vectors",
       .ports = {port("in1", "in", "n", "a"), port("in2", "in", "n", "b"),
                 port("out", "out", "1", "a . b")},
       .params = {},
       .equation = "y = Σ_k a[k] b[k]",
       .reference = "",
       .notes = "Stateless; out feeds through from both inputs."},
      [](const std::string& id, Attributes&) -> Made { return std::make_unique<DotProduct>(id); });

  r.add({.type = "CrossProduct",
         .category = "math",
         .summary = "Cross product: planar (2-D, scalar) or spatial (3-D)",
         .ports = {port("in1", "in", "2 or 3", "a"), port("in2", "in", "as in1", "b"),
                   port("out", "out", "1 or 3", "a x b")},
         .params = {},
         .equation = "2-D: y = a_x b_y - a_y b_x; 3-D: y = a x b",
         .reference = "",
         .notes = "Stateless; out feeds through from both inputs."},
        [](const std::string& id, Attributes&) -> Made {
          return std::make_unique<CrossProduct>(id);
        });

  r.add({.type = "Norm",
         .category = "math",
         .summary = "Euclidean norm",
         .ports = {port("in", "in", "inherited", "u"), port("out", "out", "1", "|u|")},
         .params = {},
         .equation = "y = sqrt(Σ_k u[k]^2)",
         .reference = "",
         .notes = "Stateless; out feeds through."},
        [](const std::string& id, Attributes&) -> Made { return std::make_unique<Norm>(id); });

  r.add(
      {.type = "Atan2",
       .category = "math",
       .summary = "Four-quadrant arctangent atan2(in1, in2)",
       .ports = {port("in1", "in", "inherited", "y (ordinate)"),
                 port("in2", "in", "as in1 or 1", "x (abscissa)"),
                 port("out", "out", "common shape", "angle in (-pi, pi]", "rad")},
       .params = {},
       .equation = "out = atan2(in1, in2)",
       .reference = "",
       .notes = "Stateless; out feeds through. Jumps by 2 pi on the negative x axis (see Unwrap)."},
      [](const std::string& id, Attributes&) -> Made { return std::make_unique<Atan2>(id); });

  r.add({.type = "Unwrap",
         .category = "math",
         .summary = "Continuous angle from a wrapped one",
         .ports = {port("in", "in", "inherited", "wrapped angle", "rad"),
                   port("out", "out", "as in", "unwrapped angle", "rad")},
         .params = {},
         .equation = "y = u + 2 pi k, k updated at major steps when u jumps by more than pi",
         .reference = "",
         .notes = "Memory k, u_last, primed. Assumes the true change between major steps is "
                  "below pi (limit max_step). Minor steps apply the same correction relative to "
                  "u_last, so the output is continuous within a step. Feeds through."},
        [](const std::string& id, Attributes&) -> Made { return std::make_unique<Unwrap>(id); });

  r.add({.type = "Abs",
         .category = "math",
         .summary = "Element-wise absolute value",
         .ports = {port("in", "in", "inherited", "u"), port("out", "out", "as in", "|u|")},
         .params = {},
         .equation = "y = |u|",
         .reference = "",
         .notes = "Stateless; out feeds through. No zero crossing (continuous output)."},
        [](const std::string& id, Attributes&) -> Made { return std::make_unique<Abs>(id); });

  r.add({.type = "MinMax",
         .category = "math",
         .summary = "Element-wise min/max over inputs, or over the elements of one input",
         .ports = {port("in1..inN", "in", "inherited", "u_i ('in' when N = 1)"),
                   port("out", "out", "common shape / 1", "y")},
         .params = {{"function", "string", "min", "-", "'min' or 'max'", ""},
                    {"inputs", "int", "1", "-", "number of inputs", ""}},
         .equation = "y = min_i u_i (element-wise); one input: y = min_k u[k]",
         .reference = "",
         .notes = "Stateless; out feeds through. No zero crossings (continuous output)."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<MinMax>(id, p.get<std::string>("function", "min"),
                                          p.get<int>("inputs", 1));
        });
}

}  // namespace blocks
