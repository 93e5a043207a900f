#include "blocks/arm/polynomial.h"

namespace blocks::arm {

Coefficients cubic_coefficients(const Boundary& b, double tf) {
  const double dq = b.qf - b.q0;
  // K-13, with the end velocities of the same boundary problem (v0 = vf = 0: as printed).
  return {b.q0, b.v0, 3.0 * dq / (tf * tf) - (2.0 * b.v0 + b.vf) / tf,
          -2.0 * dq / (tf * tf * tf) + (b.v0 + b.vf) / (tf * tf), 0.0, 0.0};
}

Coefficients quintic_coefficients(const Boundary& b, double tf) {
  const double t2 = tf * tf, t3 = t2 * tf, t4 = t3 * tf, t5 = t4 * tf;
  // K-14 as printed ("/ 2t_f^3" is division by (2 t_f^3), EK-15).
  return {b.q0, b.v0, b.acc0 / 2.0,
          (20.0 * b.qf - 20.0 * b.q0 - (8.0 * b.vf + 12.0 * b.v0) * tf -
           (3.0 * b.acc0 - b.accf) * t2) / (2.0 * t3),
          (30.0 * b.q0 - 30.0 * b.qf + (14.0 * b.vf + 16.0 * b.v0) * tf +
           (3.0 * b.acc0 - 2.0 * b.accf) * t2) / (2.0 * t4),
          (12.0 * b.qf - 12.0 * b.q0 - (6.0 * b.vf + 6.0 * b.v0) * tf -
           (b.acc0 - b.accf) * t2) / (2.0 * t5)};
}

PolySample evaluate(const Coefficients& a, double tf, double tau) {
  PolySample s;
  // Outside [0, tf] the motion has not started or is over: hold the end position at rest.
  // The end points themselves belong to the polynomial (K-13/K-14's boundary values).
  if (tau < 0.0) {
    s.q = a[0];
    return s;
  }
  if (tau > tf) {
    s.q = a[0] + tf * (a[1] + tf * (a[2] + tf * (a[3] + tf * (a[4] + tf * a[5]))));
    return s;
  }
  const double t = tau;
  // Horner for theta, thetadot = a1 + 2 a2 t + ..., thetaddot = 2 a2 + 6 a3 t + ... (K-13/K-14)
  s.q = a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * (a[4] + t * a[5]))));
  s.qd = a[1] + t * (2.0 * a[2] + t * (3.0 * a[3] + t * (4.0 * a[4] + t * 5.0 * a[5])));
  s.qdd = 2.0 * a[2] + t * (6.0 * a[3] + t * (12.0 * a[4] + t * 20.0 * a[5]));
  return s;
}

}  // namespace blocks::arm
