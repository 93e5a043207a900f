#include "blocks/cobot/arc_length_estimator.h"

#include <cmath>

#include "blocks/math/checks.h"
#include "engine/infra/errors.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kArcLengthEstimatorRegistration{
    {.type = "ArcLengthEstimator",
     .category = "cobot",
     .summary = "Arc length of the reference point nearest the measured pose (discrete)",
     .params =
         [] {
           std::vector<engine::ParamDoc> params = {
               {"period", "double", "0.001", "s", "sample time of the estimator", "", "> 0"},
               {"offset", "double", "0", "s", "sample-time offset", "", "0 <= offset < period"},
               {"s0", "double", "0", "m",
                "estimate before the first sample (SPEC [I]: start of path)", "", "finite"},
               {"init_iterations", "int", "0", "-",
                "extra (6.1) iterations at the first sample (Appendix B: start at the fixed "
                "point at rest)",
                "", "[0, 100000]"}};
           for (const engine::ParamDoc& d : path_param_docs()) params.push_back(d);
           return params;
         }(),
     .equation = "s^(1) = s^(0) + (R_c^(1) - R_r(s^(0))) . T_r(s^(0)), once per sample; "
                 "outputs the reference at s^(1)",
     .reference = "Fig 6.1, 6.2; eq. (6.1) / S-61; SPEC 2.12, 4.8, A.6",
     .notes = "Discrete (period, offset): state [s^(0), primed]; outputs feed through from "
              "R_c at hits and are held between them. The reference path is the block's own "
              "(attributes of WorkspaceReference; a user path needs only R, and `blocksim check` "
              "checks it as WorkspaceReference does). At rest the estimate stays at the foot "
              "point; on a line it reaches it in one step."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      ArcLengthEstimator::Params e;
      e.period = p.get<double>("period");
      e.offset = p.get<double>("offset");
      e.s0 = p.get<double>("s0");
      e.init_iterations = p.get<int>("init_iterations");
      return std::make_unique<ArcLengthEstimator>(id, e, read_path_params(p), &p.scope());
    }};

ArcLengthEstimator::ArcLengthEstimator(std::string id, const Params& p,
                                       const WorkspaceReference::Params& path,
                                       const engine::ExpressionScope* scope)
    : Block(std::move(id), "ArcLengthEstimator"), p_(p) {
  if (!(p.period > 0.0) || !std::isfinite(p.period))
    throw engine::ParameterError(
        "period", "attribute 'period': expected a sample time > 0 s, got " + checks::num(p.period));
  if (!(p.offset >= 0.0 && p.offset < p.period))
    throw engine::ParameterError(
        "offset",
        "attribute 'offset': expected 0 <= offset < period, got " + checks::num(p.offset));
  checks::finite("s0", p.s0);
  if (p.init_iterations < 0 || p.init_iterations > 100000)
    throw engine::ParameterError("init_iterations",
                                 "attribute 'init_iterations': expected 0..100000, got " +
                                     std::to_string(p.init_iterations));
  path_ = std::make_unique<WorkspaceReference>(this->id() + ".path", path, scope);
  R_c_ = declare_input("R_c", engine::Shape::vector(3), "m", "measured pose [X, Y, l_u theta]");
  estimate_ = declare_cache("estimate", &ArcLengthEstimator::calc_estimate, {R_c_});
  s_hat_ =
      declare_output("s_hat", engine::Shape::scalar(), &ArcLengthEstimator::calc_s, {R_c_}, "m",
                     "estimated arc length");
  declare_output("R_ref", engine::Shape::vector(3), &ArcLengthEstimator::calc_R, {R_c_}, "m",
                 "R_r(s_hat)");
  declare_output("T_ref", engine::Shape::vector(3), &ArcLengthEstimator::calc_T, {R_c_}, "-",
                 "T_r(s_hat)");
  declare_output("kN_ref", engine::Shape::vector(3), &ArcLengthEstimator::calc_kN, {R_c_}, "1/m",
                 "kappaN_r(s_hat)");
  x_ = declare_discrete_state("s_prev_primed", Eigen::Vector2d(p.s0, 0.0));
  set_sample_time(engine::SampleTime::discrete(p.period, p.offset));
}

std::vector<std::string> ArcLengthEstimator::check_warnings() const {
  return path_->check_warnings();  // the reference path's own check (a user path's)
}

double ArcLengthEstimator::step(double s_prev, const Eigen::Vector3d& R_c) const {
  const cobot::PathPoint ref = path_->at(s_prev);
  return s_prev + (R_c - ref.R).dot(ref.T);  // eq. (6.1) / S-61
}

void ArcLengthEstimator::calc_estimate(const engine::Eval& ev, Estimate& e) const {
  const auto x = ev.discrete_state(x_);
  const Eigen::Vector3d R_c = ev.input(R_c_);
  double s = x[0];
  const int n = x[1] == 0.0 ? p_.init_iterations + 1 : 1;  // first sample: settle at rest
  for (int k = 0; k < n; ++k) s = step(s, R_c);
  e.s_hat = s;
  e.ref = path_->at(s);  // R_r, T_r, kappaN_r at s_hat
}

void ArcLengthEstimator::calc_s(const engine::Eval& ev, engine::VectorRef y) const {
  y[0] = ev.cache(estimate_).s_hat;
}

void ArcLengthEstimator::calc_R(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.cache(estimate_).ref.R;  // R_r(s_hat)
}

void ArcLengthEstimator::calc_T(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.cache(estimate_).ref.T;
}

void ArcLengthEstimator::calc_kN(const engine::Eval& ev, engine::VectorRef y) const {
  y = ev.cache(estimate_).ref.kN;
}

void ArcLengthEstimator::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  xd[0] = ev.output(s_hat_)[0];  // s^(0) <- s^(1)
  xd[1] = 1.0;                   // primed
}

}  // namespace blocks
