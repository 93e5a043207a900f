#include "blocks/math/fcn.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string_view>

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "blocks/math/port_names.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/loading/muparser_support.h"
#include "engine/model/eval.h"
#include "engine/model/expr_taylor.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kFcnRegistration{
    {.type = "Fcn",
     .category = "math",
     .summary = "Scalar or vector expression of the inputs (muparser)",
     .ports = {{"in1..inN", "in", "inherited", "-", "u_i ('in' when N = 1)"}},
     .params = {{"expr", "expr", "", "-",
                 "expression(s) over u1..uN, u1[k] (1-based elements), u/u[k] when N = 1, "
                 "t, diagram parameters; 'a, b' gives a 2-vector",
                 "sin(u1) + 2*u1"},
                {"inputs", "int", "1", "-", "number of inputs", "", ">= 1"},
                {"derivative", "int", "0", "-",
                 "D > 0: out = [f; df/dx; ...; d^D f/dx^D], x = wrt (exact, by automatic "
                 "differentiation)",
                 "", "[0, 3]"},
                {"wrt", "string", "u1", "-",
                 "variable of the derivatives: u (N = 1), uI (a scalar input) or t", "",
                 "u | uI | t"}},
     .equation = "y = f(u1, ..., uN, t); derivative D > 0: y = [f; f'; ...; f^(D)], "
                 "f^(k) = d^k f / d wrt^k",
     .reference = "",
     .notes = "Stateless; out feeds through from every input. Compiled once; diagram "
              "parameters are bound as constants when the block is built. With derivative D "
              "> 0 the output has m (D + 1) elements (m expressions), stacked by derivative; "
              "at a joint of a piecewise expression (?:, comparisons, abs, min, max) the "
              "derivatives are those of the branch the value takes (one-sided)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const int n = p.get<int>("inputs");
      const std::string expr = p.require<std::string>("expr");
      const int derivative = p.get<int>("derivative");
      return std::make_unique<Fcn>(id, n, expr, &p.scope(), derivative,
                                   p.get<std::string>("wrt"));
    }};

struct Fcn::Scratch final : engine::BlockScratch {
  std::vector<double> vars;  // input elements and t; never resized (the parser holds pointers)
  mu::Parser parser;
};

Fcn::Fcn(std::string id, int inputs, const std::string& expr, const engine::ExpressionScope* params,
         int derivative, const std::string& wrt)
    : Block(std::move(id), "Fcn"), expr_(expr), derivative_(derivative) {
  const int n = checks::count("inputs", inputs);
  if (derivative < 0 || derivative > 3)
    throw engine::ParameterError("derivative", "attribute 'derivative': expected 0..3, got " +
                                                   std::to_string(derivative));
  if (derivative > 0) {
    // wrt: "t", "u" (N = 1) or "uI", I in 1..N
    const std::string_view w(wrt);
    int input = -2;
    if (w == "t")
      input = -1;
    else if (w == "u" && n == 1)
      input = 0;
    else if (w.size() > 1 && w[0] == 'u' && w.size() <= 7 &&
             std::all_of(w.begin() + 1, w.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
             w[1] != '0') {
      const int i = std::stoi(std::string(w.substr(1)));
      if (i >= 1 && i <= n)
        input = i - 1;
    }
    if (input == -2)
      throw engine::ParameterError(
          "wrt", "attribute 'wrt': expected " +
                     std::string(n == 1 ? "u, u1" : "u1..u" + std::to_string(n)) +
                     " or t (the variable of the derivatives), got '" + wrt + "'");
    wrt_input_ = input;
  }
  for (int i = 0; i < n; ++i)
    in_.push_back(declare_input(numbered_port("in", i, n), engine::Shape::inherited(), "",
                                "u_i ('in' when N = 1)"));
  const std::string text = engine::mup::rewrite_indexing(expr);

  // Which elements of each input the expression uses: the words uI and uI__k (and u, u__k
  // when N = 1), i.e. the whole-word matches of u(\d+)(__(\d+))? (of u(1?)(__(\d+))? when
  // N = 1).
  vars_of_.resize(n);
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  const auto digits = [](std::string_view s) {
    return !s.empty() &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  for (std::size_t b = 0; b < text.size();) {
    if (!word(text[b])) {
      ++b;
      continue;
    }
    std::size_t e = b;
    while (e < text.size() && word(text[e])) ++e;
    const std::string_view w(text.data() + b, e - b);
    b = e;
    if (w[0] != 'u')
      continue;
    const std::size_t sep = w.find("__");
    const std::string_view stem =
        w.substr(1, sep == std::string_view::npos ? w.size() - 1 : sep - 1);
    const std::string_view element =
        sep == std::string_view::npos ? std::string_view() : w.substr(sep + 2);
    if (n == 1 ? !(stem.empty() || stem == "1") : !digits(stem))
      continue;
    if (sep != std::string_view::npos && !digits(element))
      continue;
    const int i = stem.empty() ? 1 : std::stoi(std::string(stem.substr(0, 6)));
    if (i < 1 || i > n)
      continue;  // unknown name: muparser reports it below
    if (sep != std::string_view::npos)
      vars_of_[i - 1].count =
          std::max(vars_of_[i - 1].count,
                   checks::index1("expr", std::stod(std::string(element.substr(0, 10)))));
    else
      vars_of_[i - 1].plain = true;
  }
  int total = 0;
  for (auto& v : vars_of_) {
    v.offset = total;
    total += v.count;
  }
  num_vars_ = total + 1;  // last slot: t
  std::vector<double> probe(num_vars_, 0.0);

  // Built and checked here, then held const: after construction it is only copied.
  auto prototype = std::make_unique<mu::Parser>();
  mu::Parser& p = *prototype;
  const auto define_var = [&](const std::string& name, int index) {
    p.DefineVar(name, &probe[index]);
    var_names_.emplace_back(name, index);
  };
  try {
    engine::mup::define_functions(p);
    define_var("t", total);
    for (int i = 0; i < n; ++i) {
      std::vector<std::string> stems{"u" + std::to_string(i + 1)};
      if (n == 1)
        stems.push_back("u");
      for (const auto& stem : stems) {
        define_var(stem, vars_of_[i].offset);
        for (int k = 1; k <= vars_of_[i].count; ++k)
          define_var(stem + "__" + std::to_string(k), vars_of_[i].offset + k - 1);
      }
    }
    if (params) {
      const auto& own = p.GetVar();  // the block's own names shadow parameters
      engine::mup::define_parameters(p, *params,
                                     [&](const std::string& name) { return own.count(name) > 0; });
    }
    p.SetExpr(text);
    int m = 0;
    p.Eval(m);  // checks the expression and counts its results
    results_ = m;
    tape_ = engine::mup::tape_of(p, probe.data(), num_vars_, m, derivative_ > 0);
    if (derivative_ > 0) {
      if (!tape_)
        throw engine::ParameterError(
            "expr", "in '" + expr +
                        "': the expression cannot be differentiated (an assignment, or more "
                        "than " +
                        std::to_string(engine::ExprTape::kMaxStack - 1) +
                        " values pending at once); derivative needs an expression tape");
      if (const auto fn = engine::mup::function_without_rule(p, *tape_))
        throw engine::ParameterError("expr", "in '" + expr + "': function '" + *fn +
                                                 "' has no derivative rule (derivative = " +
                                                 std::to_string(derivative_) + ")");
      wrt_var_ = wrt_input_ < 0 ? total : vars_of_[wrt_input_].offset;
    }
    differentiable_ = tape_ && !engine::mup::function_without_rule(p, *tape_);
    if (tape_) {
      tape_vars_.assign(2 * static_cast<std::size_t>(num_vars_), 0);
      tape_vars_[2 * total] = -1;  // t
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < vars_of_[i].count; ++k) {
          tape_vars_[2 * (vars_of_[i].offset + k)] = i;
          tape_vars_[2 * (vars_of_[i].offset + k) + 1] = k;
        }
    }
    if (derivative_ == 0)
      out_ = declare_output("out", engine::Shape::vector(m), &Fcn::calc_y,
                            engine::Feedthrough::all(), "", "y", "m (comma-separated expressions)");
    else
      out_ = declare_output("out", engine::Shape::vector(m * (derivative_ + 1)), &Fcn::calc_y,
                            engine::Feedthrough::all(), "", "y = [f; f'; ...; f^(D)]",
                            "m (D + 1)");
  } catch (const mu::Parser::exception_type& e) {
    // Show rewritten names as written: "u1__2" -> "u1[2]".
    const std::string msg = engine::mup::restore_indexing(e.GetMsg());
    throw engine::ParameterError("expr", "in '" + expr + "': " + msg + " (names: u1..u" +
                                             std::to_string(n) + ", u1[k], t, diagram parameters)");
  }
  prototype_ = std::move(prototype);
}

Fcn::~Fcn() = default;

engine::Kernel Fcn::kernel(engine::OutputPort) const {
  engine::Kernel k;
  if (tape_ && derivative_ == 0) {
    k.op = engine::KernelOp::kExpr;
    k.expr = &*tape_;
    k.idx = tape_vars_.data();
  }
  return k;
}

std::unique_ptr<engine::BlockScratch> Fcn::make_scratch() const {
  if (tape_ || derivative_ > 0)
    return nullptr;
  auto s = std::make_unique<Scratch>();
  s->vars.assign(num_vars_, 0.0);
  s->parser = *prototype_;  // functions, constants and the expression; variables rebound:
  for (const auto& [name, index] : var_names_) s->parser.DefineVar(name, &s->vars[index]);
  int m = 0;
  s->parser.Eval(m);  // compiles to bytecode now, so evaluation in the run does not allocate
  return s;
}

void Fcn::infer_sizes(engine::SizeContext& ctx) const {
  for (std::size_t i = 0; i < in_.size(); ++i) {
    const engine::Shape s = ctx.input(in_[i]);
    if (!s.known())
      continue;
    const std::string name = "u" + std::to_string(i + 1);
    if (vars_of_[i].plain && s.size() != 1)
      ctx.fail("input '" + inputs()[i].name + "' has " + std::to_string(s.size()) +
               " elements but '" + expr_ + "' uses " + name + " as a scalar; write its elements " +
               name + "[1].." + name + "[" + std::to_string(s.size()) + "]");
    if (derivative_ > 0 && wrt_input_ == static_cast<int>(i) && s.size() != 1)
      ctx.fail("input '" + inputs()[i].name + "' has " + std::to_string(s.size()) +
               " elements; the derivatives (derivative = " + std::to_string(derivative_) +
               ") are with respect to it, which must be a scalar");
    if (vars_of_[i].count > 1 && s.size() < vars_of_[i].count)
      ctx.fail("'" + expr_ + "' uses " + name + "[" + std::to_string(vars_of_[i].count) +
               "] but input '" + inputs()[i].name + "' has " + std::to_string(s.size()) +
               " elements");
  }
}

template <int N>
void Fcn::calc_derivatives(const engine::Eval& ev, engine::VectorRef y) const {
  using T = engine::Taylor<N>;
  T r[engine::ExprTape::kMaxStack];
  const auto var = [&](int v) {
    const int input = tape_vars_[2 * v];
    const double x = input < 0 ? ev.t() : ev.input(in_[input])[tape_vars_[2 * v + 1]];
    return v == wrt_var_ ? T::variable(x) : T::constant(x);
  };
  engine::evaluate_taylor<N>(*tape_, var, r, results_);
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < results_; ++j) y[k * results_ + j] = r[j].derivative(k);
}

void Fcn::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  switch (derivative_) {
    case 1:
      return calc_derivatives<2>(ev, y);
    case 2:
      return calc_derivatives<3>(ev, y);
    case 3:
      return calc_derivatives<4>(ev, y);
    default:
      break;
  }
  if (tape_) {
    engine::run_kernel(kernel(out_), ev.kernel_args(y));  // y = f(u, t), muparser's bytecode
    return;
  }
  Scratch& s = ev.scratch<Scratch>();
  for (std::size_t i = 0; i < in_.size(); ++i) {
    const auto u = ev.input(in_[i]);
    const auto& v = vars_of_[i];
    for (int k = 0; k < v.count && k < u.size(); ++k) s.vars[v.offset + k] = u[k];
  }
  s.vars.back() = ev.t();
  int m = 0;
  const double* r = s.parser.Eval(m);
  for (int k = 0; k < y.size() && k < m; ++k) y[k] = r[k];
}

bool Fcn::output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                          engine::JacobianSink& J) const {
  if (derivative_ != 0 || !differentiable_)
    return false;
  return kernel_jacobian(kernel(o), ev, ev.output_shape(o).size(), J);
}

std::string Fcn::nondifferentiable(const engine::Eval& ev) const {
  if (derivative_ != 0 || !tape_)
    return "";
  // The branches taken (expr_taylor.h's decision signature) at the point and with one input
  // element moved to its neighbouring double: a change means the point is on a joint.
  using T = engine::Taylor<1>;
  T r[engine::ExprTape::kMaxStack];
  const auto signature = [&](int moved, double toward) {
    std::uint64_t h = 1469598103934665603ULL;
    const auto var = [&](int v) {
      const int input = tape_vars_[2 * v];
      double x = input < 0 ? ev.t() : ev.input(in_[input])[tape_vars_[2 * v + 1]];
      if (v == moved)
        x = std::nextafter(x, toward);
      return T::constant(x);
    };
    engine::evaluate_taylor<1>(*tape_, var, r, results_, &h);
    return h;
  };
  const std::uint64_t here = signature(-1, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (int v = 0; v < num_vars_; ++v) {
    const int input = tape_vars_[2 * v];
    if (input < 0)
      continue;
    if (signature(v, inf) == here && signature(v, -inf) == here)
      continue;
    const int element = tape_vars_[2 * v + 1];
    const std::string name =
        "u" + std::to_string(input + 1) +
        (vars_of_[input].count > 1 ? "[" + std::to_string(element + 1) + "]" : std::string());
    return "'" + expr_ + "' is at a joint of its pieces in " + name + " = " +
           checks::num(ev.input(in_[input])[element]) +
           ": the derivatives of the branch the value takes are used";
  }
  return "";
}

}  // namespace blocks
