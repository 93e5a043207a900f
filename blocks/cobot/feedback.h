#pragma once
/// Feedback of chapter 6 (Fig. 6.5) and the measured signals it compares with the reference.
///
/// WorkspaceFeedback — curvature compensation, eq. (6.2) = S-62:
///   dkN = (G_1 / L^2) (R_ref - R_c) + sigma (G_2 / L) (T_ref - T_c)
///   sigma = 1 (printed law), or sign(U) with tangent_sign = "U" (SPEC C.6: needed only when
///   the tangent is taken along the path's forward direction; off by default).
///   Errors are reference minus actual (SPEC 2.12). G_1, G_2 are diagonal gains on (X, Y,
///   l_u theta) (scalars are broadcast); L is the unit constant (SPEC P-9: 1 m).
///
/// ResizeFeedback — resize compensation, eq. (6.5) = S-65, with an optional damping term that
/// the dissertation does not have (the printed law alone makes the size error an undamped
/// oscillator in s, SPEC 2.12 and A.5):
///   ddE_fb = (G_3 / L^2) (E_ref - E_c) [ + (G_4 / L) (dE_ref - dE_c) ]
///   The inputs dE_ref and dE_c exist only when G4 is given.
///   G_3 is one gain per wheel; use +10 for the helix too (erratum ER-16: the printed -10
///   diverges).
///
/// MeasuredMotion — measured tangent and speed along the path (Fig. 6.5 "RobotFeedback",
/// SPEC 4.9 [I]):  T_c = R_dot / |R_dot|,  U = T_ref . R_dot.
///   With |R_dot| < min_speed (robot at rest) the tangent is undefined: T_c = T_ref (no
///   tangent error) and U = T_ref . R_dot.
///
/// MeasuredResize — the measured resize coordinates of one wheel (Fig. 6.5 "SizeFeedback"):
///   E_c = [l_c, alpha],  dE_c = [l_dot / U, 0]  (dl/ds from the time rate; 0 while
///   |U| < min_speed).
///
/// All four are stateless and feed through from every input.

#include <string>

#include <Eigen/Core>

#include "engine/model/block.h"

namespace blocks {

class WorkspaceFeedback final : public engine::Block {
 public:
  WorkspaceFeedback(std::string id, const Eigen::Vector3d& G1, const Eigen::Vector3d& G2,
                    double L, bool tangent_sign);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef y) const;
  Eigen::Vector3d G1_, G2_;
  double L_;
  bool sign_;
  engine::InputPort R_ref_, T_ref_, R_c_, T_c_, U_;
};

class ResizeFeedback final : public engine::Block {
 public:
  /// damping: include the G4 term and its inputs.
  ResizeFeedback(std::string id, double G3, double L, bool damping, double G4);

 private:
  void calc(const engine::Eval& ev, engine::VectorRef y) const;
  double G3_, L_, G4_;
  bool damping_;
  engine::InputPort E_ref_, E_c_, dE_ref_, dE_c_;
};

class MeasuredMotion final : public engine::Block {
 public:
  MeasuredMotion(std::string id, double min_speed);

 private:
  void calc_T(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_U(const engine::Eval& ev, engine::VectorRef y) const;
  double min_speed_;
  engine::InputPort R_dot_, T_ref_;
};

class MeasuredResize final : public engine::Block {
 public:
  MeasuredResize(std::string id, double alpha, double min_speed);

 private:
  void calc_E(const engine::Eval& ev, engine::VectorRef y) const;
  void calc_dE(const engine::Eval& ev, engine::VectorRef y) const;
  double alpha_, min_speed_;
  engine::InputPort l_c_, l_dot_, U_;
};

}  // namespace blocks
