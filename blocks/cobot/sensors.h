#pragma once
/// Sensors of the prototype: the encoder chain of Fig 7.2 (SPEC 4.10) and the measuring-arm
/// kinematics of Fig 7.3 (SPEC 4.11). The hardware data (counts per revolution, gear ratios'
/// sign, offsets, link lengths d_1, d_2) are not given in the thesis (ER-30): all are
/// parameters.
///
/// Encoder (Fig 7.2 "Encoder"): a sampled incremental encoder read by the I/O board,
///
///   counts[k] = floor(ratio · angle(t_k) · N / 2π)              N = counts_per_rev
///
///   Discrete (period, offset): counts are taken at the sample hits and held in between, the
///   way the prototype's I/O board reads the counters each control sample (P-6: 1 ms). This
///   was chosen over a continuous quantiser with zero crossings at every count boundary,
///   which would stop the solver at each count. ratio (default 1) is the encoder turns per
///   joint turn (10 for the 1:10 belt of the disc and arm joints 1-2, 5 for arm joint 3,
///   SPEC 4.10); a negative ratio counts the other way. Values within 1e-12 (relative) below
///   a count boundary count as having reached it, so that EncoderToAngle's angles map back to
///   their own counts despite rounding. Stateless; counts feed through from angle at the hits.
///
/// EncoderToAngle (Fig 7.2 "ToRad" + "Ratio" + "Offset"):
///
///   angle = 2π · counts / (N · ratio) + offset
///
///   Parameters counts_per_rev N (required), ratio (1), offset [rad] (0; the initial angle of
///   the joint, not given in the thesis). Stateless; angle feeds through from counts. The
///   round trip Encoder → EncoderToAngle returns the angle rounded down to the resolution
///   2π / (N |ratio|) (plus the offset).
///
/// ArmKinematics (Fig 7.3), eqs. (3.6)-(3.8) / S-9..S-11 and the rates S-12:
///
///   X = d_1 cos θ_1 + d_2 cos(θ_1 + θ_2)                                  eq. (3.6) / S-9
///   Y = d_1 sin θ_1 + d_2 sin(θ_1 + θ_2)                                  eq. (3.7) / S-10
///   θ = θ_1 + θ_2 + θ_3                                                   eq. (3.8) / S-11
///   Ẋ = −d_1 sin θ_1 θ̇_1 − d_2 sin(θ_1 + θ_2)(θ̇_1 + θ̇_2)                       S-12
///   Ẏ =  d_1 cos θ_1 θ̇_1 + d_2 cos(θ_1 + θ_2)(θ̇_1 + θ̇_2)                       S-12
///   θ̇ = θ̇_1 + θ̇_2 + θ̇_3                                                        S-12
///
///   Parameters d1, d2 [m] > 0 (required, ER-30), l_u [m/rad] (1). Stateless; R feeds
///   through from q, R_dot from q and q_dot.
///
/// All calc functions are allocation-free.

#include <string>

#include "engine/model/block.h"

namespace blocks {

class Encoder final : public engine::Block {
 public:
  Encoder(std::string id, double counts_per_rev, double period, double offset, double ratio);

 private:
  void calc_counts(const engine::Eval& ev, engine::VectorRef y) const;

  double counts_per_rev_, ratio_;
  engine::InputPort angle_;
};

class EncoderToAngle final : public engine::Block {
 public:
  EncoderToAngle(std::string id, double counts_per_rev, double ratio, double offset);

 private:
  void calc_angle(const engine::Eval& ev, engine::VectorRef y) const;

  double counts_per_rev_, ratio_, offset_;
  engine::InputPort counts_;
};

class ArmKinematics final : public engine::Block {
 public:
  ArmKinematics(std::string id, double d1, double d2, double l_u);

 private:
  void calc_R(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_R_dot(const engine::Eval& ev, engine::VectorRef y) const;

  double d1_, d2_, l_u_;
  engine::InputPort q_, q_dot_;
};

}  // namespace blocks
