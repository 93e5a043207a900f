#include "blocks/cobot/sensors.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "blocks/discrete/sample_period.h"
#include "blocks/math/checks.h"
#include "engine/model/eval.h"

namespace blocks {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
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

// ---- Encoder --------------------------------------------------------------------------------

Encoder::Encoder(std::string id, double counts_per_rev, double period, double offset, double ratio)
    : Block(std::move(id), "Encoder"),
      counts_per_rev_(checked_counts_per_rev(counts_per_rev)),
      ratio_(checked_ratio(ratio)) {
  set_sample_time(checked_sample_time(period, offset));
  angle_ = declare_input("angle", engine::Shape::inherited(), "rad");
  declare_output("counts", engine::Shape::inherited(), &Encoder::calc_counts, {angle_}, "count");
}

void Encoder::calc_counts(const engine::Eval& ev, engine::VectorRef y) const {
  const auto angle = ev.input(angle_);
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    const double x = ratio_ * angle[i] * counts_per_rev_ / kTwoPi;     // shaft turns × N
    y[i] = std::floor(x + kBoundaryTol * std::max(1.0, std::abs(x)));  // floor(angle N / 2π)
  }
}

// ---- EncoderToAngle -------------------------------------------------------------------------

EncoderToAngle::EncoderToAngle(std::string id, double counts_per_rev, double ratio, double offset)
    : Block(std::move(id), "EncoderToAngle"),
      counts_per_rev_(checked_counts_per_rev(counts_per_rev)),
      ratio_(checked_ratio(ratio)),
      offset_(checks::finite("offset", offset)) {
  counts_ = declare_input("counts", engine::Shape::inherited(), "count");
  declare_output("angle", engine::Shape::inherited(), &EncoderToAngle::calc_angle, {counts_},
                 "rad");
}

void EncoderToAngle::calc_angle(const engine::Eval& ev, engine::VectorRef y) const {
  // ToRad (2π/N), Ratio (1/ratio), Offset: Fig 7.2.
  y = (kTwoPi / (counts_per_rev_ * ratio_)) * ev.input(counts_).array() + offset_;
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
  q_ = declare_input("q", engine::Shape::vector(3), "rad");
  q_dot_ = declare_input("q_dot", engine::Shape::vector(3), "rad/s");
  declare_output("R", engine::Shape::vector(3), &ArmKinematics::calc_R, {q_}, "m");
  declare_output("R_dot", engine::Shape::vector(3), &ArmKinematics::calc_R_dot, {q_, q_dot_},
                 "m/s");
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
