#include "blocks/arm/dh_chain.h"

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "blocks/arm/dh_params.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks::arm {

using engine::Shape;

namespace {

DhTable checked(DhTable table) {
  const std::string problem = check_table(table);
  if (!problem.empty()) throw engine::ParameterError("dh", "DH table: " + problem);
  return table;
}

Eigen::VectorXd joint_vector(const std::string& name, const Eigen::VectorXd& q,
                             const DhTable& table) {
  if (q.size() != static_cast<Eigen::Index>(table.size()))
    throw engine::ParameterError(name, "expected " + std::to_string(table.size()) +
                                           " joint values (one per row of the DH table), got " +
                                           std::to_string(q.size()));
  checks::finite(name, Eigen::MatrixXd(q));
  return q;
}

}  // namespace

const engine::BlockRegistration kDhChainRegistration{
    {.type = "DhChain",
     .category = "arm",
     .summary = "Forward kinematics of a Denavit-Hartenberg chain: flange pose, link frames, "
                "Jacobian",
     // Declared only with frames/links/jacobian = "true" (the example instance has none).
     .ports = {{"frames", "out", "4x4n", "-, m", "^0_iT, i = 1..n (frames=\"true\")"},
               {"links", "out", "4x4n", "-, m", "^{i-1}_iT (links=\"true\")"},
               {"J", "out", "6xn", "m, -",
                "geometric Jacobian [dp/dq; omega per qdot] (jacobian=\"true\")"}},
     .params = {dh_param_doc(), joints_param_doc(), angles_param_doc(),
                {"frames", "bool", "false", "-", "output every link frame", ""},
                {"links", "bool", "false", "-", "output every link transform", ""},
                {"jacobian", "bool", "false", "-", "output the geometric Jacobian", ""}},
     .equation = kDhEquation,
     .reference = "SPEC 8.2 K-7, K-8, K-9 corrected (EK-4, EK-5, EK-6 T(a) last entry 1, "
                  "EK-7 element (2,3) = -cos th sin al); table SPEC 8.6",
     .notes = "Stateless; feeds through from q. theta_i = direction q_i + theta_off_i "
              "(revolute), d_i = direction q_i + d_i (prismatic). At most 12 joints."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double unit = angle_unit(p);
      DhTable t = read_dh_table(p, unit);
      DhChain::Outputs o;
      o.frames = p.get<bool>("frames");
      o.links = p.get<bool>("links");
      o.jacobian = p.get<bool>("jacobian");
      return std::make_unique<DhChain>(id, std::move(t), o);
    }};

const engine::BlockRegistration kCartesianPointStorageRegistration{
    {.type = "CartesianPointStorage",
     .category = "arm",
     .summary = "Taught start/end joint configurations -> start/end TCP poses through FK "
                "(Fig 2.14)",
     .params = {dh_param_doc(), joints_param_doc(), angles_param_doc(),
                {"q_start", "vector", "", "angles, m", "taught start configuration", "[0 -1]"},
                {"q_end", "vector", "", "angles, m", "taught end configuration", "[0.5 -1]"}},
     .equation = std::string("[R p; 0 1] = ^0_nT(q_start), ^0_nT(q_end); ") + kDhEquation,
     .reference = "Fig 2.14; SPEC 4.14, 8.5; K-8, K-9",
     .notes = "No inputs; constant sample time (the teach pendant's configurations are "
              "parameters)."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double unit = angle_unit(p);
      const DhTable t = read_dh_table(p, unit);
      const Eigen::VectorXd qs =
          joint_values_in_rad(t, p.require<Eigen::VectorXd>("q_start"), unit);
      const Eigen::VectorXd qe = joint_values_in_rad(t, p.require<Eigen::VectorXd>("q_end"), unit);
      return std::make_unique<CartesianPointStorage>(id, t, qs, qe);
    }};

const engine::BlockRegistration kInverseKinematicsRegistration{
    {.type = "InverseKinematics",
     .category = "arm",
     .summary = "Inverse kinematics of a DH chain: damped least squares on position and "
                "orientation, warm-started, discrete",
     .params = {dh_param_doc(), joints_param_doc(), angles_param_doc(),
                {"q0", "vector", "", "angles, m", "initial guess (warm start of sample 0)",
                 "[0 -1]"},
                {"period", "double", "0.001", "s", "sample period", "", "> 0"},
                {"damping", "double", "0.001", "m", "lambda of the damped least squares", "",
                 ">= 0"},
                {"max_iterations", "int", "100", "-", "iterations before giving up", "",
                 "[1, 100000]"},
                {"tol_position", "double", "1e-11", "m", "position tolerance", "", "> 0"},
                {"tol_orientation", "double", "1e-11", "rad", "orientation tolerance", "",
                 "> 0"},
                {"max_step", "double", "0.2", "rad, m", "largest joint step per iteration", "",
                 "> 0"}},
     .equation = "e = [p_t - p(q); log(R_t R(q)^T)], dq = J^T (J J^T + lambda^2 I)^-1 e, "
                 "q <- clamp(q + dq, lower, upper) with backtracking, until |e_p| <= "
                 "tol_position and |e_o| <= tol_orientation",
     .reference = "Fig 2.14 (inverse kinematics); SPEC 4.14, 8.5, P-10; FK by K-8, K-9",
     .notes = "Discrete (period); discrete state 'q' = the previous sample's solution (warm "
              "start). Feeds through from p and R at its hits. Not converged within "
              "max_iterations (unreachable or beyond the limits): run-time error naming the "
              "block and the time."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double unit = angle_unit(p);
      DhTable t = read_dh_table(p, unit);
      const Eigen::VectorXd q0 = joint_values_in_rad(t, p.require<Eigen::VectorXd>("q0"), unit);
      IkOptions o;
      o.damping = p.get<double>("damping");
      o.max_iterations = p.get<int>("max_iterations");
      o.tol_position = p.get<double>("tol_position");
      o.tol_orientation = p.get<double>("tol_orientation");
      o.max_step = p.get<double>("max_step");
      const double period = p.get<double>("period");
      return std::make_unique<InverseKinematics>(id, std::move(t), q0, o, period);
    }};

DhChain::DhChain(std::string id, DhTable table, Outputs extra)
    : Block(std::move(id), "DhChain"), table_(checked(std::move(table))) {
  const int n = static_cast<int>(table_.size());
  const auto all = engine::Feedthrough::all();
  q_ = declare_input("q", Shape::vector(n), "rad, m", "joint values (axis values A_i)", "n");
  declare_output("T", Shape::matrix(4, 4), &DhChain::calc_T, all, "-, m", "^0_nT flange pose");
  declare_output("p", Shape::vector(3), &DhChain::calc_p, all, "m", "flange position");
  declare_output("R", Shape::matrix(3, 3), &DhChain::calc_R, all, "-", "flange rotation");
  if (extra.frames)
    declare_output("frames", Shape::matrix(4, 4 * n), &DhChain::calc_frames, all, "-, m",
                   "^0_iT, i = 1..n (frames=\"true\")", "4x4n");
  if (extra.links)
    declare_output("links", Shape::matrix(4, 4 * n), &DhChain::calc_links, all, "-, m",
                   "^{i-1}_iT (links=\"true\")", "4x4n");
  if (extra.jacobian)
    declare_output("J", Shape::matrix(6, n), &DhChain::calc_J, all, "m, -",
                   "geometric Jacobian [dp/dq; omega per qdot] (jacobian=\"true\")", "6xn");
}

void DhChain::calc_T(const engine::Eval& ev, engine::VectorRef y) const {
  Eigen::Map<Eigen::Matrix4d>(y.data()) = forward(table_, ev.input(q_));  // K-9
}

void DhChain::calc_p(const engine::Eval& ev, engine::VectorRef y) const {
  y = forward(table_, ev.input(q_)).topRightCorner<3, 1>();  // k of ^0_nT, K-3/K-9
}

void DhChain::calc_R(const engine::Eval& ev, engine::VectorRef y) const {
  Eigen::Map<Eigen::Matrix3d>(y.data()) = forward(table_, ev.input(q_)).topLeftCorner<3, 3>();
}

void DhChain::calc_frames(const engine::Eval& ev, engine::VectorRef y) const {
  forward(table_, ev.input(q_), y.data());  // ^0_iT, i = 1..n, K-9
}

void DhChain::calc_links(const engine::Eval& ev, engine::VectorRef y) const {
  forward(table_, ev.input(q_), nullptr, y.data());  // ^{i-1}_iT, K-8
}

void DhChain::calc_J(const engine::Eval& ev, engine::VectorRef y) const {
  const Jacobian J = jacobian(table_, ev.input(q_));
  Eigen::Map<Eigen::MatrixXd>(y.data(), 6, J.cols()) = J;
}

CartesianPointStorage::CartesianPointStorage(std::string id, const DhTable& table,
                                             const Eigen::VectorXd& q_start,
                                             const Eigen::VectorXd& q_end)
    : Block(std::move(id), "CartesianPointStorage"),
      q_start_(joint_vector("q_start", q_start, checked(table))),
      q_end_(joint_vector("q_end", q_end, table)),
      T_start_(forward(table, q_start_)),  // FK of the taught configurations, K-9
      T_end_(forward(table, q_end_)) {
  const int n = static_cast<int>(table.size());
  const auto none = engine::kNoFeedthrough;
  declare_output("p_start", Shape::vector(3), &CartesianPointStorage::calc_p_start, none, "m",
                 "start TCP position");
  declare_output("p_end", Shape::vector(3), &CartesianPointStorage::calc_p_end, none, "m",
                 "end TCP position");
  declare_output("R_start", Shape::matrix(3, 3), &CartesianPointStorage::calc_R_start, none, "-",
                 "start TCP rotation");
  declare_output("R_end", Shape::matrix(3, 3), &CartesianPointStorage::calc_R_end, none, "-",
                 "end TCP rotation");
  declare_output("q_start", Shape::vector(n), &CartesianPointStorage::calc_q_start, none,
                 "rad, m", "taught start configuration", "n");
  declare_output("q_end", Shape::vector(n), &CartesianPointStorage::calc_q_end, none, "rad, m",
                 "taught end configuration", "n");
  set_sample_time(engine::SampleTime::constant());
}

void CartesianPointStorage::calc_p_start(const engine::Eval&, engine::VectorRef y) const {
  y = T_start_.topRightCorner<3, 1>();
}
void CartesianPointStorage::calc_p_end(const engine::Eval&, engine::VectorRef y) const {
  y = T_end_.topRightCorner<3, 1>();
}
void CartesianPointStorage::calc_R_start(const engine::Eval&, engine::VectorRef y) const {
  Eigen::Map<Eigen::Matrix3d>(y.data()) = T_start_.topLeftCorner<3, 3>();
}
void CartesianPointStorage::calc_R_end(const engine::Eval&, engine::VectorRef y) const {
  Eigen::Map<Eigen::Matrix3d>(y.data()) = T_end_.topLeftCorner<3, 3>();
}
void CartesianPointStorage::calc_q_start(const engine::Eval&, engine::VectorRef y) const {
  y = q_start_;
}
void CartesianPointStorage::calc_q_end(const engine::Eval&, engine::VectorRef y) const {
  y = q_end_;
}

InverseKinematics::InverseKinematics(std::string id, DhTable table, const Eigen::VectorXd& q0,
                                     IkOptions options, double period)
    : Block(std::move(id), "InverseKinematics"),
      table_(checked(std::move(table))),
      options_(options) {
  if (!(period > 0.0) || !std::isfinite(period))
    throw engine::ParameterError("period", "expected a sample period > 0 s, got " +
                                               checks::num(period));
  if (!(options_.damping >= 0.0) || !std::isfinite(options_.damping))
    throw engine::ParameterError("damping", "expected damping >= 0 m, got " +
                                                checks::num(options_.damping));
  if (options_.max_iterations < 1 || options_.max_iterations > 100000)
    throw engine::ParameterError("max_iterations", "expected 1..100000 iterations, got " +
                                                       std::to_string(options_.max_iterations));
  for (const auto& [name, v] : {std::pair{"tol_position", options_.tol_position},
                                {"tol_orientation", options_.tol_orientation},
                                {"max_step", options_.max_step}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw engine::ParameterError(name, std::string("expected ") + name + " > 0, got " +
                                             checks::num(v));
  const Eigen::VectorXd q_init = joint_vector("q0", q0, table_);
  for (std::size_t j = 0; j < table_.size(); ++j)
    if (q_init[j] < table_[j].lower || q_init[j] > table_[j].upper)
      throw engine::ParameterError(
          "q0", "joint " + std::to_string(j + 1) + ": initial value " + checks::num(q_init[j]) +
                    " outside its limits [" + checks::num(table_[j].lower) + ", " +
                    checks::num(table_[j].upper) + "]");
  const int n = static_cast<int>(table_.size());
  p_ = declare_input("p", Shape::vector(3), "m", "target flange position");
  R_ = declare_input("R", Shape::matrix(3, 3), "-", "target flange rotation");
  q_out_ = declare_output("q", Shape::vector(n), &InverseKinematics::calc_q,
                          engine::Feedthrough::all(), "rad, m",
                          "joint solution (within the limits)", "n");
  status_out_ = declare_output("status", Shape::vector(3), &InverseKinematics::calc_status,
                               engine::Feedthrough::all(), "-",
                               "[converged 1/0, iterations, residual max(|e_p| m, |e_o| rad)]");
  q_prev_ = declare_discrete_state("q", q_init);
  set_sample_time(engine::SampleTime::discrete(period));
}

IkResult InverseKinematics::solve(const engine::Eval& ev) const {
  const Eigen::Matrix4d target =
      make_transform(Eigen::Matrix3d(ev.input_matrix(R_)), Eigen::Vector3d(ev.input(p_)));
  // Warm start: the previous sample's solution (discrete state "q").
  IkResult r = solve_ik(table_, target, ev.discrete_state(q_prev_), options_);
  if (!r.converged) {
    std::ostringstream os;
    os.precision(6);
    os << "inverse kinematics: target p = [" << target.topRightCorner<3, 1>().transpose()
       << "] m not reached in " << r.iterations << " iterations (position error "
       << r.position_error << " m, orientation error " << r.orientation_error
       << " rad; tolerances " << options_.tol_position << " m, " << options_.tol_orientation
       << " rad): the pose is unreachable (outside the workspace or beyond the joint limits) "
          "or too far from the previous sample's solution";
    throw std::domain_error(os.str());
  }
  return r;
}

void InverseKinematics::calc_q(const engine::Eval& ev, engine::VectorRef y) const {
  y = solve(ev).q;
}

void InverseKinematics::calc_status(const engine::Eval& ev, engine::VectorRef y) const {
  const IkResult r = solve(ev);
  y[0] = r.converged ? 1.0 : 0.0;
  y[1] = r.iterations;
  y[2] = std::max(r.position_error, r.orientation_error);
}

void InverseKinematics::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  xd = ev.output(q_out_);  // warm start of the next sample
}

}  // namespace blocks::arm
