#include "blocks/continuous/state_space.h"

#include "blocks/jacobian_kernels.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kTransferFcnRegistration{
    {.type = "TransferFcn",
     .category = "continuous",
     .summary = "SISO transfer function num(s)/den(s), proper",
     .ports = {},
     .params = {{"num", "vector", "", "-", "numerator, descending powers of s", "[1]"},
                {"den", "vector", "", "-", "denominator, descending powers of s, den[0] != 0",
                 "[1 2 1]"}},
     .equation = "Y(s)/U(s) = num(s)/den(s); controllable canonical state-space form",
     .reference = "",
     .notes = "States: len(den) - 1, zero initially. Feedthrough only when biproper "
              "(D = b0 != 0)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const Eigen::VectorXd num = p.require<Eigen::VectorXd>("num");
      return std::make_unique<TransferFcn>(id, num, p.require<Eigen::VectorXd>("den"));
    }};

const engine::BlockRegistration kStateSpaceRegistration{
    {.type = "StateSpace",
     .category = "continuous",
     .summary = "Linear state-space system",
     .ports = {},
     .params = {{"A", "matrix", "", "-", "n x n", "[0 1; -1 -0.5]"},
                {"B", "matrix", "", "-", "n x m", "[0; 1]"},
                {"C", "matrix", "", "-", "p x n (a row literal [a b] is a 1 x n row)", "[1 0]"},
                {"D", "matrix", "", "-", "p x m; 0 means zeros", "0"},
                {"x0", "vector", "0", "-", "initial state (n, or a scalar broadcast)", ""}},
     .equation = "dx/dt = A x + B u, y = C x + D u",
     .reference = "",
     .notes = "Feedthrough only when D has a non-zero entry."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::MatrixXd A = p.require<Eigen::MatrixXd>("A");
      Eigen::MatrixXd B = p.require<Eigen::MatrixXd>("B");
      Eigen::MatrixXd C = p.require<Eigen::MatrixXd>("C");
      Eigen::MatrixXd D = p.require<Eigen::MatrixXd>("D");
      Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0");
      return std::make_unique<StateSpace>(id, std::move(A), std::move(B), std::move(C),
                                          std::move(D), std::move(x0));
    }};
namespace {

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

// A row literal "[a b c]" arrives as a column; read it as the row the context demands.
Eigen::MatrixXd as_row_if(bool cond, const Eigen::MatrixXd& M) {
  return cond ? Eigen::MatrixXd(M.transpose()) : M;
}

LinearSystem::Matrices realise(const Eigen::VectorXd& num, const Eigen::VectorXd& den) {
  if (den.size() == 0 || den[0] == 0.0)
    throw engine::ParameterError("den", "expected a non-zero leading coefficient, got " +
                                            (den.size() ? checks::num(den[0]) : "nothing"));
  if (num.size() == 0)
    throw engine::ParameterError("num", "expected at least one coefficient");
  if (num.size() > den.size())
    throw engine::ParameterError("num", "expected a proper transfer function (at most " +
                                            std::to_string(den.size()) + " coefficients like " +
                                            "den), got " + std::to_string(num.size()));
  checks::finite("num", Eigen::MatrixXd(num));
  checks::finite("den", Eigen::MatrixXd(den));
  const Eigen::Index n = den.size() - 1;
  const Eigen::VectorXd a = den / den[0];  // a[0] = 1
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 1);
  b.tail(num.size()) = num / den[0];
  LinearSystem::Matrices s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.D = Eigen::MatrixXd::Constant(1, 1, b[0]);
  if (n > 0) {
    s.A.row(0) = -a.tail(n).transpose();
    s.A.bottomLeftCorner(n - 1, n - 1).setIdentity();
    s.B(0, 0) = 1.0;
    s.C.row(0) = (b.tail(n) - a.tail(n) * b[0]).transpose();
  }
  s.x0 = Eigen::VectorXd::Zero(n);
  return s;
}

}  // namespace

LinearSystem::Matrices check_state_space(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                                         Eigen::MatrixXd D, Eigen::VectorXd x0) {
  for (auto [name, M] : {std::pair{"A", &A}, {"B", &B}, {"C", &C}, {"D", &D}})
    checks::finite(name, *M);
  if (A.rows() != A.cols() || A.size() == 0)
    throw engine::ParameterError("A", "expected a square n x n matrix, got " + dims(A));
  const Eigen::Index n = A.rows();
  B = as_row_if(n == 1 && B.cols() == 1 && B.rows() > 1, B);
  if (B.rows() != n)
    throw engine::ParameterError(
        "B", "expected " + std::to_string(n) + " rows (A is " + dims(A) + "), got " + dims(B));
  C = as_row_if(n > 1 && C.cols() == 1 && C.rows() == n, C);
  if (C.cols() != n)
    throw engine::ParameterError(
        "C", "expected " + std::to_string(n) + " columns (A is " + dims(A) + "), got " + dims(C));
  const Eigen::Index m = B.cols(), p = C.rows();
  if (D.size() == 1 && D(0, 0) == 0.0)
    D = Eigen::MatrixXd::Zero(p, m);
  D = as_row_if(p == 1 && m > 1 && D.cols() == 1 && D.rows() == m, D);
  if (D.rows() != p || D.cols() != m)
    throw engine::ParameterError("D", "expected " + std::to_string(p) + "x" + std::to_string(m) +
                                          " (rows of C x columns of B), got " + dims(D));
  if (x0.size() == 0)
    x0 = Eigen::VectorXd::Zero(n);
  if (x0.size() == 1 && n > 1)
    x0 = Eigen::VectorXd::Constant(n, x0[0]);
  if (x0.size() != n)
    throw engine::ParameterError("x0", "expected " + std::to_string(n) + " initial states (A is " +
                                           dims(A) + "), got " + std::to_string(x0.size()));
  checks::finite("x0", Eigen::MatrixXd(x0));
  return {std::move(A), std::move(B), std::move(C), std::move(D), std::move(x0)};
}

LinearSystem::LinearSystem(std::string id, std::string type, Matrices m)
    : Block(std::move(id), std::move(type)),
      A_(std::move(m.A)),
      B_(std::move(m.B)),
      C_(std::move(m.C)),
      D_(std::move(m.D)) {
  // TransferFcn is SISO (1, 1); StateSpace's sizes follow B and C (m, p).
  const bool siso = this->type() == "TransferFcn";
  in_ = declare_input("in", engine::Shape::vector(static_cast<int>(B_.cols())), "", "u",
                      siso ? "" : "m");
  const bool feedthrough = (D_.array() != 0.0).any();
  declare_output("out", engine::Shape::vector(static_cast<int>(C_.rows())), &LinearSystem::calc_y,
                 feedthrough ? engine::Feedthrough::all() : engine::kNoFeedthrough, "", "y",
                 siso ? "" : "p");
  has_state_ = A_.rows() > 0;
  if (has_state_)
    x_ = declare_state("x", std::move(m.x0));
}

void LinearSystem::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y.noalias() = D_ * ev.input(in_);  // y = C x + D u
  if (has_state_)
    y.noalias() += C_ * ev.state(x_);
}

void LinearSystem::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  if (!has_state_)
    return;
  xdot.noalias() = A_ * ev.state(x_);  // ẋ = A x + B u
  xdot.noalias() += B_ * ev.input(in_);
}

StateSpace::StateSpace(std::string id, Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C,
                       Eigen::MatrixXd D, Eigen::VectorXd x0)
    : LinearSystem(std::move(id), "StateSpace",
                   check_state_space(std::move(A), std::move(B), std::move(C), std::move(D), std::move(x0))) {}

TransferFcn::TransferFcn(std::string id, const Eigen::VectorXd& num, const Eigen::VectorXd& den)
    : LinearSystem(std::move(id), "TransferFcn", realise(num, den)) {}

bool LinearSystem::output_jacobian(engine::OutputPort, const engine::Eval&,
                                   engine::JacobianSink& J) const {
  write_input(J, D_, in_);
  if (has_state_)
    write_state(J, C_);
  return true;
}

bool LinearSystem::derivative_jacobian(const engine::Eval&, engine::JacobianSink& J) const {
  if (!has_state_)
    return true;
  write_state(J, A_);
  write_input(J, B_, in_);
  return true;
}

}  // namespace blocks
