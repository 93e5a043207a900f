#include "blocks/math/fcn.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string_view>

#include "blocks/math/checks.h"
#include "blocks/math/port_names.h"
#include "engine/loading/attributes.h"
#include "engine/loading/muparser_support.h"
#include "engine/model/eval.h"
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
                {"inputs", "int", "1", "-", "number of inputs", "", ">= 1"}},
     .equation = "y = f(u1, ..., uN, t)",
     .reference = "",
     .notes = "Stateless; out feeds through from every input. Compiled once; diagram "
              "parameters are bound as constants when the block is built."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const int n = p.get<int>("inputs");
      return std::make_unique<Fcn>(id, n, p.require<std::string>("expr"), &p.scope());
    }};

struct Fcn::Scratch final : engine::BlockScratch {
  std::vector<double> vars;  // input elements and t; never resized (the parser holds pointers)
  mu::Parser parser;
};

Fcn::Fcn(std::string id, int inputs, const std::string& expr, const engine::ExpressionScope* params)
    : Block(std::move(id), "Fcn"), expr_(expr) {
  const int n = checks::count("inputs", inputs);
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
    tape_ = engine::mup::tape_of(p, probe.data(), num_vars_, m);
    if (tape_) {
      tape_vars_.assign(2 * static_cast<std::size_t>(num_vars_), 0);
      tape_vars_[2 * total] = -1;  // t
      for (int i = 0; i < n; ++i)
        for (int k = 0; k < vars_of_[i].count; ++k) {
          tape_vars_[2 * (vars_of_[i].offset + k)] = i;
          tape_vars_[2 * (vars_of_[i].offset + k) + 1] = k;
        }
    }
    out_ = declare_output("out", engine::Shape::vector(m), &Fcn::calc_y, engine::Feedthrough::all(),
                          "", "y", "m (comma-separated expressions)");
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
  if (tape_) {
    k.op = engine::KernelOp::kExpr;
    k.expr = &*tape_;
    k.idx = tape_vars_.data();
  }
  return k;
}

std::unique_ptr<engine::BlockScratch> Fcn::make_scratch() const {
  if (tape_)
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
    if (vars_of_[i].count > 1 && s.size() < vars_of_[i].count)
      ctx.fail("'" + expr_ + "' uses " + name + "[" + std::to_string(vars_of_[i].count) +
               "] but input '" + inputs()[i].name + "' has " + std::to_string(s.size()) +
               " elements");
  }
}

void Fcn::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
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

}  // namespace blocks
