#include "blocks/discrete/discrete_state_space.h"

#include "blocks/continuous/state_space.h"
#include "blocks/discrete/sample_period.h"
#include "blocks/jacobian_kernels.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kDiscreteStateSpaceRegistration{
    {.type = "DiscreteStateSpace",
     .category = "discrete",
     .summary = "Linear discrete-time state-space system",
     .ports = {},
     .params = {{"A", "matrix", "", "-", "n x n", "[0.5 0.1; 0 0.8]"},
                {"B", "matrix", "", "-", "n x m", "[0; 1]"},
                {"C", "matrix", "", "-", "p x n (a row literal [a b] is a 1 x n row)", "[1 0]"},
                {"D", "matrix", "", "-", "p x m; 0 means zeros", "0"},
                {"x0", "vector", "0", "-", "initial state (n, or a scalar broadcast)", "",
                 "finite"},
                discrete_period_doc(),
                discrete_offset_doc()},
     .equation = "x[k+1] = A x[k] + B u[k], y[k] = C x[k] + D u[k]",
     .reference = "",
     .notes = "Discrete state x (n). Feedthrough only when D has a non-zero entry. Sample time "
              "(period, offset), output held between hits."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      Eigen::MatrixXd A = p.require<Eigen::MatrixXd>("A");
      Eigen::MatrixXd B = p.require<Eigen::MatrixXd>("B");
      Eigen::MatrixXd C = p.require<Eigen::MatrixXd>("C");
      Eigen::MatrixXd D = p.require<Eigen::MatrixXd>("D");
      Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0");
      const double period = p.require<double>("period");
      return std::make_unique<DiscreteStateSpace>(id, std::move(A), std::move(B), std::move(C),
                                                  std::move(D), std::move(x0), period,
                                                  p.get<double>("offset"));
    }};

namespace discrete_state_space {

// The next state, computed into a buffer of its own (x[k+1] depends on all of x[k]).
struct Scratch final : engine::BlockScratch {
  explicit Scratch(Eigen::Index n) : next(Eigen::VectorXd::Zero(n)) {}
  Eigen::VectorXd next;
};

}  // namespace discrete_state_space

DiscreteStateSpace::DiscreteStateSpace(std::string id, Eigen::MatrixXd A, Eigen::MatrixXd B,
                                       Eigen::MatrixXd C, Eigen::MatrixXd D, Eigen::VectorXd x0,
                                       double period, double offset)
    : Block(std::move(id), "DiscreteStateSpace") {
  LinearSystem::Matrices m = check_state_space(std::move(A), std::move(B), std::move(C),
                                               std::move(D), std::move(x0));
  set_sample_time(checked_sample_time(period, offset));
  A_ = std::move(m.A);
  B_ = std::move(m.B);
  C_ = std::move(m.C);
  D_ = std::move(m.D);
  in_ = declare_input("in", engine::Shape::vector(static_cast<int>(B_.cols())), "", "u[k]", "m");
  const bool feedthrough = (D_.array() != 0.0).any();
  declare_output("out", engine::Shape::vector(static_cast<int>(C_.rows())),
                 &DiscreteStateSpace::calc_y, feedthrough ? engine::Feedthrough{in_} : engine::kNoFeedthrough, "", "y[k]", "p");
  x_ = declare_discrete_state("x", std::move(m.x0));
}

std::unique_ptr<engine::BlockScratch> DiscreteStateSpace::make_scratch() const {
  return std::make_unique<discrete_state_space::Scratch>(A_.rows());
}

void DiscreteStateSpace::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  y.noalias() = C_ * ev.discrete_state(x_);  // y[k] = C x[k] + D u[k]
  y.noalias() += D_ * ev.input(in_);
}

void DiscreteStateSpace::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  auto& next = ev.scratch<discrete_state_space::Scratch>().next;
  next.noalias() = A_ * xd;  // x[k+1] = A x[k] + B u[k]
  next.noalias() += B_ * ev.input(in_);
  xd = next;
}

bool DiscreteStateSpace::output_jacobian(engine::OutputPort, const engine::Eval&,
                                         engine::JacobianSink& J) const {
  write_discrete_state(J, C_);
  write_input(J, D_, in_);
  return true;
}

bool DiscreteStateSpace::discrete_jacobian(const engine::Eval&, engine::JacobianSink& J) const {
  write_discrete_state(J, A_);
  write_input(J, B_, in_);
  return true;
}

}  // namespace blocks
