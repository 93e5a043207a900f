#include "blocks/continuous/zero_pole.h"

#include <vector>

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kZeroPoleRegistration{
    {.type = "ZeroPole",
     .category = "continuous",
     .summary = "SISO transfer function k (s - z1)...(s - zm) / ((s - p1)...(s - pn)), m <= n",
     .ports = {},
     .params = {{"zeros", "matrix", "[]", "-",
                 "zeros: a column of real values, or rows [re im] with conjugate pairs; [] none",
                 ""},
                {"poles", "matrix", "", "-", "poles, as zeros; at least as many as zeros",
                 "[-1 2; -1 -2]"},
                {"gain", "double", "1", "-", "gain k", "", "finite"}},
     .equation = "Y(s)/U(s) = k prod(s - z_i) / prod(s - p_j); controllable canonical "
                 "state-space form of the expanded polynomials (as scipy.signal.zpk2ss)",
     .reference = "",
     .notes = "States: one per pole, zero initially. Feedthrough only when there are as many "
              "zeros as poles and k != 0. Complex values are rows [re im]; each needs its "
              "conjugate (same real part, opposite imaginary part, exactly) in the same list. "
              "Simulink's Zero-Pole takes complex vectors instead; it is SISO here."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const Eigen::MatrixXd zeros = p.get<Eigen::MatrixXd>("zeros");
      const Eigen::MatrixXd poles = p.require<Eigen::MatrixXd>("poles");
      return std::make_unique<ZeroPole>(id, zeros, poles, p.get<double>("gain"));
    }};

namespace zero_pole {

std::string complex_text(double re, double im) {
  return checks::num(re) + (im < 0 ? "-" : "+") + checks::num(std::abs(im)) + "i";
}

// Coefficients (descending powers of s) of the product of (s - r) over the roots given as
// rows of `roots` (n x 1 real, or n x 2 [re im]), with complex roots paired with their
// conjugates; a ParameterError naming `name` otherwise.
Eigen::VectorXd expand(const std::string& name, const Eigen::MatrixXd& roots) {
  if (roots.size() == 0)
    return Eigen::VectorXd::Ones(1);
  checks::finite(name, roots);
  if (roots.cols() != 1 && roots.cols() != 2)
    throw engine::ParameterError(name, "expected a column of real values or rows [re im], got a " +
                                           std::to_string(roots.rows()) + "x" +
                                           std::to_string(roots.cols()) + " matrix");
  const Eigen::Index n = roots.rows();
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  std::vector<double> poly{1.0};                           // descending powers
  auto times = [&poly](std::initializer_list<double> f) {  // poly *= f (descending)
    std::vector<double> out(poly.size() + f.size() - 1, 0.0);
    for (std::size_t i = 0; i < poly.size(); ++i) {
      std::size_t j = 0;
      for (double c : f) out[i + j++] += poly[i] * c;
    }
    poly = std::move(out);
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[static_cast<std::size_t>(i)])
      continue;
    const double re = roots(i, 0), im = roots.cols() == 2 ? roots(i, 1) : 0.0;
    used[static_cast<std::size_t>(i)] = true;
    if (im == 0.0) {
      times({1.0, -re});
      continue;
    }
    Eigen::Index mate = -1;
    for (Eigen::Index j = i + 1; j < n && mate < 0; ++j)
      if (!used[static_cast<std::size_t>(j)] && roots(j, 0) == re && roots(j, 1) == -im)
        mate = j;
    if (mate < 0)
      throw engine::ParameterError(
          name, "expected complex values in conjugate pairs, got " + complex_text(re, im) +
                    " (row " + std::to_string(i + 1) + ") without " + complex_text(re, -im));
    used[static_cast<std::size_t>(mate)] = true;
    times({1.0, -2.0 * re, re * re + im * im});  // (s - re)^2 + im^2
  }
  return Eigen::Map<const Eigen::VectorXd>(poly.data(), static_cast<Eigen::Index>(poly.size()));
}

}  // namespace zero_pole

ZeroPole::ZeroPole(std::string id, const Eigen::MatrixXd& zeros, const Eigen::MatrixXd& poles,
                   double gain)
    : Block(std::move(id), "ZeroPole") {
  checks::finite("gain", gain);
  const Eigen::VectorXd z = zero_pole::expand("zeros", zeros);
  den_ = zero_pole::expand("poles", poles);
  if (z.size() > den_.size())
    throw engine::ParameterError(
        "zeros", "expected a proper transfer function (at most as many zeros as poles, " +
                     std::to_string(den_.size() - 1) + "), got " + std::to_string(z.size() - 1));
  num_ = gain * z;
  const Eigen::Index n = den_.size() - 1;  // den_ is monic
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  b.tail(num_.size()) = num_;
  A_ = Eigen::MatrixXd::Zero(n, n);
  B_ = Eigen::MatrixXd::Zero(n, 1);
  C_ = Eigen::MatrixXd::Zero(1, n);
  D_ = b[0];
  if (n > 0) {
    A_.row(0) = -den_.tail(n).transpose();
    A_.bottomLeftCorner(n - 1, n - 1).setIdentity();
    B_(0, 0) = 1.0;
    C_.row(0) = (b.tail(n) - den_.tail(n) * b[0]).transpose();
  }
  in_ = declare_input("in", engine::Shape::scalar(), "", "u");
  declare_output("out", engine::Shape::scalar(), &ZeroPole::calc_y,
                 D_ != 0.0 ? engine::Feedthrough::all() : engine::kNoFeedthrough, "", "y");
  has_state_ = n > 0;
  if (has_state_)
    x_ = declare_state("x", Eigen::VectorXd::Zero(n));
}

void ZeroPole::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = D_ * ev.input(in_)[0];  // y = C x + D u
  if (has_state_)
    y[0] += C_.row(0).dot(ev.state(x_));
}

void ZeroPole::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  if (!has_state_)
    return;
  xdot.noalias() = A_ * ev.state(x_);  // ẋ = A x + B u
  xdot.noalias() += B_ * ev.input(in_);
}

bool ZeroPole::output_jacobian(engine::OutputPort, const engine::Eval&,
                               engine::JacobianSink& J) const {
  if (D_ != 0.0)
    J.input(0, in_, 0, D_);
  if (has_state_)
    write_state(J, C_);
  return true;
}

bool ZeroPole::derivative_jacobian(const engine::Eval&, engine::JacobianSink& J) const {
  if (!has_state_)
    return true;
  write_state(J, A_);
  write_input(J, B_, in_);
  return true;
}

}  // namespace blocks
