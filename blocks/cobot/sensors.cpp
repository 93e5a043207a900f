#include "blocks/cobot/sensors.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "blocks/discrete/sample_period.h"
#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

constexpr double kEncoderTwoPi = 2.0 * std::numbers::pi;
constexpr double kBoundaryTol = 1e-12;  // relative: "just below a count boundary" counts as on it

double checked_counts_per_rev(double n) {
  if (!(n >= 1.0) || n != std::floor(n) || n > 1e12)
    throw engine::ParameterError("counts_per_rev",
                                 "expected an integer number of counts per revolution >= 1, "
                                 "got " +
                                     checks::num(n) + " (not given in the thesis, ER-30)");
  return n;
}

double checked_ratio(double r) {
  if (!std::isfinite(r) || r == 0.0)
    throw engine::ParameterError("ratio",
                                 "expected a finite, non-zero gear ratio (encoder turns "
                                 "per joint turn), got " +
                                     checks::num(r));
  return r;
}

double checked_length(const std::string& name, double d) {
  if (!(d > 0.0) || !std::isfinite(d))
    throw engine::ParameterError(name, "expected a finite link length > 0 m, got " +
                                           checks::num(d) + " (not given in the thesis, ER-30)");
  return d;
}

}  // namespace

// N of Encoder and EncoderToAngle.
static engine::ParamDoc encoder_counts_per_rev_doc() {
  return {"counts_per_rev", "double", "", "count",
          "encoder counts per revolution N, an integer >= 1 (not given in the thesis, ER-30)",
          "1000", "integer >= 1"};
}

const engine::BlockRegistration kEncoderRegistration{
    {.type = "Encoder",
     .category = "cobot",
     .summary = "Sampled incremental encoder: counts = floor(ratio angle N / 2 pi)",
     .params = {encoder_counts_per_rev_doc(),
                {"ratio", "double", "1", "-",
                 "encoder turns per joint turn (10 for 1:10; negative: reversed)", "",
                 "finite, non-zero"},
                {"period", "double", "", "s", "sample period of the I/O board (P-6: 0.001)",
                 "0.001", "> 0"},
                {"offset", "double", "0", "s", "first hit, 0 <= offset < period", "",
                 "0 <= offset < period"}},
     .equation = "counts[k] = floor(ratio angle(t_k) N / (2 pi))",
     .reference = "Fig 7.2 Encoder (SPEC 4.10); N, ratios ER-30",
     .notes = "Discrete (sampled at the hits, held between). Stateless; feeds through at "
              "the hits. Values within 1e-12 (relative) below a boundary count as reached."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double n = p.require<double>("counts_per_rev");
      const double ratio = p.get<double>("ratio");
      const double period = p.require<double>("period");
      return std::make_unique<Encoder>(id, n, period, p.get<double>("offset"), ratio);
    }};

const engine::BlockRegistration kEncoderToAngleRegistration{
    {.type = "EncoderToAngle",
     .category = "cobot",
     .summary = "Encoder counts to calibrated joint angle",
     .params = {encoder_counts_per_rev_doc(),
                {"ratio", "double", "1", "-", "encoder turns per joint turn (10 for 1:10)", "",
                 "finite, non-zero"},
                {"offset", "double", "0", "rad",
                 "joint angle at zero counts (initial angle, ER-30)", "", "finite"}},
     .equation = "angle = 2 pi counts / (N ratio) + offset",
     .reference = "Fig 7.2 ToRad, Ratio, Offset (SPEC 4.10); ER-30",
     .notes = "Stateless; angle feeds through from counts."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double n = p.require<double>("counts_per_rev");
      const double ratio = p.get<double>("ratio");
      return std::make_unique<EncoderToAngle>(id, n, ratio, p.get<double>("offset"));
    }};

const engine::BlockRegistration kArmKinematicsRegistration{
    {.type = "ArmKinematics",
     .category = "cobot",
     .summary = "Measuring-arm joint angles and rates to robot pose and pose rate",
     .params = {{"d1", "double", "", "m", "link 1 length (not given, ER-30)", "0.3", "> 0"},
                {"d2", "double", "", "m", "link 2 length (not given, ER-30)", "0.3", "> 0"},
                {"l_u", "double", "1", "m/rad", "unit constant l_u", "", "> 0"}},
     .equation = "X = d1 cos th1 + d2 cos(th1 + th2), Y = d1 sin th1 + d2 sin(th1 + th2), "
                 "theta = th1 + th2 + th3; rates by differentiation",
     .reference = "Fig 7.3; eqs. (3.6)-(3.8) / S-9..S-11, S-12",
     .notes = "Stateless; R from q, R_dot from q and q_dot. Arm base at the workspace origin."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double d1 = p.require<double>("d1");
      const double d2 = p.require<double>("d2");
      return std::make_unique<ArmKinematics>(id, d1, d2, p.get<double>("l_u"));
    }};

// ---- Encoder --------------------------------------------------------------------------------

Encoder::Encoder(std::string id, double counts_per_rev, double period, double offset, double ratio)
    : Block(std::move(id), "Encoder"),
      counts_per_rev_(checked_counts_per_rev(counts_per_rev)),
      ratio_(checked_ratio(ratio)) {
  set_sample_time(checked_sample_time(period, offset));
  angle_ = declare_input("angle", engine::Shape::inherited(), "rad",
                         "joint angle driving the encoder");
  declare_output("counts", engine::Shape::inherited(), &Encoder::calc_counts, {angle_}, "count",
                 "integer-valued counts (held)", "as in");
}

void Encoder::calc_counts(const engine::Eval& ev, engine::VectorRef y) const {
  const auto angle = ev.input(angle_);
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double x = ratio_ * angle[i] * counts_per_rev_ / kEncoderTwoPi;  // shaft turns × N
    y[i] = std::floor(x + kBoundaryTol * std::max(1.0, std::abs(x)));  // floor(angle N / 2π)
  }
}

// ---- EncoderToAngle -------------------------------------------------------------------------

EncoderToAngle::EncoderToAngle(std::string id, double counts_per_rev, double ratio, double offset)
    : Block(std::move(id), "EncoderToAngle"),
      counts_per_rev_(checked_counts_per_rev(counts_per_rev)),
      ratio_(checked_ratio(ratio)),
      offset_(checks::finite("offset", offset)) {
  counts_ = declare_input("counts", engine::Shape::inherited(), "count", "encoder counts");
  declare_output("angle", engine::Shape::inherited(), &EncoderToAngle::calc_angle, {counts_},
                 "rad", "joint angle", "as in");
}

void EncoderToAngle::calc_angle(const engine::Eval& ev, engine::VectorRef y) const {
  // ToRad (2π/N), Ratio (1/ratio), Offset: Fig 7.2.
  y = (kEncoderTwoPi / (counts_per_rev_ * ratio_)) * ev.input(counts_).array() + offset_;
}

// ---- ArmKinematics --------------------------------------------------------------------------

ArmKinematics::ArmKinematics(std::string id, double d1, double d2, double l_u)
    : Block(std::move(id), "ArmKinematics"),
      d1_(checked_length("d1", d1)),
      d2_(checked_length("d2", d2)),
      l_u_(l_u) {
  if (!(l_u_ > 0.0) || !std::isfinite(l_u_))
    throw engine::ParameterError(
        "l_u", "expected a finite unit constant l_u > 0 m/rad, got " + checks::num(l_u_));
  q_ = declare_input("q", engine::Shape::vector(3), "rad", "joint angles theta_1..theta_3");
  q_dot_ = declare_input("q_dot", engine::Shape::vector(3), "rad/s", "joint rates");
  declare_output("R", engine::Shape::vector(3), &ArmKinematics::calc_R, {q_}, "m",
                 "R_c = [X, Y, l_u theta]");
  declare_output("R_dot", engine::Shape::vector(3), &ArmKinematics::calc_R_dot, {q_, q_dot_},
                 "m/s", "dR_c/dt");
}

void ArmKinematics::calc_R(const engine::Eval& ev, engine::VectorRef y) const {
  const auto q = ev.input(q_);
  const double a1 = q[0], a12 = q[0] + q[1];
  y[0] = d1_ * std::cos(a1) + d2_ * std::cos(a12);  // X, eq. (3.6) / S-9
  y[1] = d1_ * std::sin(a1) + d2_ * std::sin(a12);  // Y, eq. (3.7) / S-10
  y[2] = l_u_ * (q[0] + q[1] + q[2]);               // l_u θ, eq. (3.8) / S-11
}

void ArmKinematics::calc_R_dot(const engine::Eval& ev, engine::VectorRef y) const {
  const auto q = ev.input(q_);
  const auto qd = ev.input(q_dot_);
  const double a1 = q[0], a12 = q[0] + q[1], w12 = qd[0] + qd[1];
  y[0] = -d1_ * std::sin(a1) * qd[0] - d2_ * std::sin(a12) * w12;  // Ẋ, S-12
  y[1] = d1_ * std::cos(a1) * qd[0] + d2_ * std::cos(a12) * w12;   // Ẏ, S-12
  y[2] = l_u_ * (qd[0] + qd[1] + qd[2]);                           // l_u θ̇, S-12
}

}  // namespace blocks
