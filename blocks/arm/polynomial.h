#pragma once
/// Math core: the cubic and quintic point-to-point polynomials of Doc B (SPEC 8.4), per
/// coordinate.
///
///   K-13 cubic:   a0 = q0, a1 = 0, a2 = 3 (qf - q0)/tf^2, a3 = -2 (qf - q0)/tf^3
///                 (zero end velocities; with end velocities v0, vf the same two boundary
///                 conditions give a1 = v0, a2 = 3 (qf-q0)/tf^2 - (2 v0 + vf)/tf,
///                 a3 = -2 (qf-q0)/tf^3 + (v0 + vf)/tf^2, which reduce to K-13 for v0 = vf = 0)
///   K-14 quintic: a0 = q0, a1 = v0, a2 = acc0/2,
///                 a3 = (20 qf - 20 q0 - (8 vf + 12 v0) tf - (3 acc0 - accf) tf^2) / (2 tf^3)
///                 a4 = (30 q0 - 30 qf + (14 vf + 16 v0) tf + (3 acc0 - 2 accf) tf^2) / (2 tf^4)
///                 a5 = (12 qf - 12 q0 - (6 vf + 6 v0) tf - (acc0 - accf) tf^2) / (2 tf^5)
///                 (as printed, correct: EK-15; equal to the K-15 linear solve)

#include <array>

namespace blocks::arm {

using Coefficients = std::array<double, 6>;  ///< a0..a5 (a4 = a5 = 0 for a cubic)

struct Boundary {
  double q0 = 0.0, qf = 0.0;      ///< positions at t = 0 and t = tf
  double v0 = 0.0, vf = 0.0;      ///< velocities
  double acc0 = 0.0, accf = 0.0;  ///< accelerations (quintic only)
};

/// K-13 (tf > 0).
Coefficients cubic_coefficients(const Boundary& b, double tf);
/// K-14 (tf > 0).
Coefficients quintic_coefficients(const Boundary& b, double tf);

struct PolySample {
  double q = 0.0, qd = 0.0, qdd = 0.0;
};

/// Position, velocity and acceleration of the polynomial at tau in [0, tf], end points included
/// (there they are the boundary values q0, v0, acc0 and qf, vf, accf); before 0 it holds q(0),
/// after tf it holds q(tf), both with zero velocity and acceleration.
PolySample evaluate(const Coefficients& a, double tf, double tau);

}  // namespace blocks::arm
