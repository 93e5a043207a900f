#pragma once
/// Fcn: a scalar or vector expression of the inputs (muparser).
///
///   y = f(u1, ..., uN, t)          e.g. "sin(u1) * k",  "u1[1]*u2, u1[2] - u2"
///
/// The output has one element per comma-separated expression.
/// Names in `expr`: uI (input I, a scalar), uI[k] (element k, 1-based, of a vector input I),
/// u and u[k] as aliases of u1 when N = 1, t (time [s]), the diagram parameters (scalars, and
/// elements p[k] of vector parameters) bound as constants at construction, pi, e, and
/// muparser's functions plus floor, ceil, fmod, pow, hypot. A non-scalar input must be used
/// through its elements. The expression is compiled once per workspace (a parser evaluates on
/// an internal stack, so each simulation has its own, bound to its own variables: the block's
/// scratch) — unless muparser's bytecode of it is a tape (engine/model/expr_tape.h: anything but
/// assignments and string functions), which the execution plan runs inline on the signals, equal
/// to muparser to the last bit, with no parser per workspace. Evaluation does not allocate.
/// Stateless; out feeds through from every input.
///
/// Derivatives (`derivative` = D in 1..3, with respect to `wrt`: a scalar input u, uI, or t):
/// out = [f; df/dx; ...; d^D f/dx^D] stacked (m (D + 1) elements for m expressions), computed
/// from the same tape by forward-mode automatic differentiation (engine/model/expr_taylor.h),
/// exact to rounding; f equals the output with D = 0 bit for bit. At a joint of a piecewise
/// expression ("?:", comparisons, abs, min, max, ...) the derivatives are those of the branch
/// the value takes (one-sided).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/loading/expression.h"
#include "engine/model/block.h"
#include "engine/model/expr_tape.h"

namespace mu {
class Parser;
}

namespace blocks {

class Fcn final : public engine::Block {
 public:
  /// params: values bound as constants (block names u*, t take precedence).
  /// `derivative`: 0 (the expression only) .. 3; `wrt`: the variable of the derivatives ("u",
  /// "uI" or "t"; ignored when derivative = 0).
  Fcn(std::string id, int inputs, const std::string& expr,
      const engine::ExpressionScope* params = nullptr, int derivative = 0,
      const std::string& wrt = "u1");
  ~Fcn() override;

  void infer_sizes(engine::SizeContext& ctx) const override;
  /// The parser and its variables for one workspace (a copy of the checked prototype); none
  /// when the expression runs as a tape.
  std::unique_ptr<engine::BlockScratch> make_scratch() const override;
  /// KernelOp::kExpr when muparser's bytecode of the expression is a tape (almost always:
  /// see engine/model/expr_tape.h), so the plan evaluates it inline; kNone otherwise.
  engine::Kernel kernel(engine::OutputPort) const override;
  /// Exact, from the expression tape by forward-mode automatic differentiation (one pass per
  /// input element the expression reads), the derivatives of the branch the value takes.
  /// Not declared (numerical) with derivative > 0, without a tape, or when a function of the
  /// expression has no derivative rule.
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  /// At a joint of a piecewise expression (a comparison, "?:", abs, min, max, floor, ... that
  /// decides differently just above or below an input element's value): that element and
  /// that the branch the value takes is differentiated.
  std::string nondifferentiable(const engine::Eval& ev) const override;
  /// Whether the expression runs as a tape (no parser per workspace).
  bool uses_tape() const { return tape_.has_value(); }
  /// The expression as given.
  const std::string& expr() const { return expr_; }

 private:
  struct InputVars {
    int offset = 0;      // into vars_
    int count = 1;       // elements bound: 1..max referenced index
    bool plain = false;  // used as a whole ("u1"), so must be a scalar
  };
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const;
  template <int N>
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef y) const;

  std::string expr_;
  struct Scratch;
  std::vector<InputVars> vars_of_;
  int num_vars_ = 0;                                    // input elements, then t
  std::vector<std::pair<std::string, int>> var_names_;  // parser name -> index into the vars
  std::unique_ptr<const mu::Parser> prototype_;  // checked at construction; only copied after
  std::optional<engine::ExprTape> tape_;   // the prototype's bytecode, when it is a tape
  std::vector<int> tape_vars_;             // per tape variable: input, element (input -1: t)
  int derivative_ = 0;   // derivatives output (0: the expression only)
  bool differentiable_ = false;  // a tape with a derivative rule for every function
  int wrt_var_ = -1;     // tape variable of the derivatives (derivative > 0)
  int wrt_input_ = -1;   // its input (-1: t)
  int results_ = 1;      // comma-separated expressions
  std::vector<engine::InputPort> in_;
  engine::OutputPort out_;
};

}  // namespace blocks
