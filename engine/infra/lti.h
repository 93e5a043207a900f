#pragma once
/// Numerics of linear time-invariant state-space models x' = A x + B u, y = C x + D u
/// (continuous, h = 0) or x[k+1] = A x[k] + B u[k], y = C x + D u (discrete, sample time h > 0):
/// poles with their damping and natural frequency, DC gain, frequency response, exact
/// zero-order-hold discretisation, gain and phase margins of a SISO loop, and SISO zeros.
///
/// Pure functions over Eigen matrices; nothing here knows about diagrams or blocks.

#include <Eigen/Core>
#include <complex>
#include <functional>
#include <vector>

namespace engine::lti {

/// One pole with its damping ratio and natural frequency (rad/s).
/// Continuous: zeta = -Re(p)/|p|, wn = |p|. Discrete (sample time h): the same of the equivalent
/// continuous pole s = log(z)/h (principal logarithm), as MATLAB's damp does.
/// A pole at the origin (continuous) has wn = 0 and zeta = NaN (damping is undefined there);
/// a discrete pole at z = 0 has wn = +inf and zeta = 1.
struct Pole {
  std::complex<double> value;
  double damping = 0.0;
  double natural_frequency = 0.0;
};

/// Eigenvalues of the square matrix A with their damping and natural frequency, sorted by
/// natural frequency, then by imaginary part (a conjugate pair: negative imaginary part first).
/// `h` = 0: continuous; `h` > 0: discrete with that sample time.
std::vector<Pole> poles(const Eigen::MatrixXd& A, double h = 0.0);

/// The steady-state gain of the model.
struct DcGain {
  /// Continuous: -C A^-1 B + D; discrete: C (I - A)^-1 B + D (outputs x inputs).
  Eigen::MatrixXd gain;
  /// True when A (continuous) or I - A (discrete) is singular to working precision: the model
  /// has a pole at s = 0 (z = 1). Then each channel is reduced to its controllable and
  /// observable part (Krylov bases, rank decided at 1e-10 ||A||_F); an entry is +inf (whatever
  /// the sign of the gain near s = 0) where that pole remains, and finite where the channel
  /// does not see it.
  bool singular = false;
};
DcGain dcgain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
              const Eigen::MatrixXd& D, double h = 0.0);

/// Frequency response G(jw) = C (jw I - A)^-1 B + D (continuous) or
/// G(e^{jwh}) = C (e^{jwh} I - A)^-1 B + D (discrete), one outputs x inputs complex matrix per
/// frequency of `w` (rad/s).
///
/// Method: A is reduced once to upper Hessenberg form H = Q^T A Q (orthogonal Q, O(n^3)); at
/// each frequency (sI - H) X = Q^T B is solved by Gaussian elimination with partial pivoting
/// specialised to the Hessenberg structure (O(n^2) per input column), and G = C Q X + D.
/// At a frequency where sI - A is exactly singular (s is a pole) the entries are +inf.
std::vector<Eigen::MatrixXcd> freqresp(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                       const std::vector<double>& w, double h = 0.0);

/// Exact zero-order-hold discretisation with sample time h > 0:
/// [[Ad, Bd], [0, I]] = expm([[A, B], [0, 0]] h). C and D are unchanged.
struct Discrete {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
};
Discrete c2d_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h);

/// Unit step response from the zero state: one outputs x inputs matrix per time of `t` (entry
/// (i, j): output i when input j steps from 0 to 1 at t = 0, the others stay 0), ascending times
/// >= 0. Continuous (h = 0): exact at every t, each interval advanced by the zero-order-hold
/// discretisation (a step is held constant), one matrix exponential per distinct interval
/// length. Discrete (h > 0): the output at sample k = floor(t/h) (held between samples).
std::vector<Eigen::MatrixXd> step(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                  const std::vector<double>& t, double h = 0.0);

/// Gain and phase margins of a SISO loop transfer function L (the loop closed by negative
/// unit feedback).
///
/// gain_margin = 1/|L(jw_pc)| at a phase crossover w_pc (L real and negative, phase -180 deg);
/// phase_margin = 180 + angle(L(jw_gc)) in degrees, wrapped to (-180, 180], at a gain crossover
/// w_gc (|L| = 1). When there are several crossovers the reported margin is the one closest to
/// instability: the gain margin with the smallest |log GM|, the phase margin with the smallest
/// |PM|; all crossovers are listed. No phase crossover: gain_margin = +inf and its frequency is
/// NaN; no gain crossover: phase_margin = +inf and its frequency is NaN.
struct Crossover {
  double frequency = 0.0;  ///< rad/s
  double margin = 0.0;     ///< gain margin (absolute) or phase margin (deg) at it
};
struct Margins {
  double gain_margin = 0.0;             ///< absolute (20 log10 for dB)
  double phase_crossover = 0.0;         ///< rad/s, where the gain margin is measured
  double phase_margin = 0.0;            ///< degrees
  double gain_crossover = 0.0;          ///< rad/s, where the phase margin is measured
  std::vector<Crossover> phase_crossovers;  ///< every phase crossover found, by frequency
  std::vector<Crossover> gain_crossovers;   ///< every gain crossover found, by frequency
};

/// Margins of the loop L evaluated by `L(w)` (w in rad/s), located on the ascending frequency
/// grid `w` (a crossover between two grid points is found; two crossings between the same two
/// points are missed) and each refined by a bracketing root search (Illinois regula falsi) on
/// log|L| = 0 and Im L = 0 (with Re L < 0) to the last few bits of w.
Margins margins(const std::function<std::complex<double>(double)>& L, const std::vector<double>& w);

/// Margins of the SISO loop (A, B, C, D) (1 input, 1 output), continuous (h = 0) or discrete
/// (h > 0), searched on default_grid(A, h).
Margins margins(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                const Eigen::MatrixXd& D, double h = 0.0);

/// The frequency grid margins(A, B, C, D, h) searches: logarithmic, 200 points per decade, from
/// 1e-3 x the smallest nonzero natural frequency of the poles (1e-3 rad/s if none) to 1e3 x the
/// largest (1e3 rad/s if none) for a continuous model; the same low end up to the Nyquist
/// frequency pi/h for a discrete one.
std::vector<double> default_grid(const Eigen::MatrixXd& A, double h = 0.0);

/// Finite invariant zeros of the SISO model (A, B, C, D): the finite generalised eigenvalues
/// lambda of the Rosenbrock pencil [[A, B], [C, D]] - lambda [[I, 0], [0, 0]] (QZ). An
/// eigenvalue alpha/beta counts as finite when |beta| > 1e-10 x sqrt(n) (the norm of the
/// right-hand matrix); the others are the zeros at infinity. Sorted by modulus, then by
/// imaginary part. The invariant zeros of a non-minimal model include its uncontrollable and
/// unobservable modes (a pole cancelled by a zero), as MATLAB's tzero reports them. A transfer
/// function that is identically zero (a singular pencil) has no zeros: the list is empty.
std::vector<std::complex<double>> zeros(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& D);

/// A state-space model x' = A x + B u, y = C x + D u (or its discrete counterpart).
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
};

/// The inverse system of a square model with an invertible D (as many outputs as inputs):
/// (A - B D^-1 C, B D^-1, -D^-1 C, D^-1), whose transfer function is G(s)^-1 wherever neither
/// has a pole; the same formula holds for a discrete model. Throws std::invalid_argument when D
/// is not square or is singular (its reciprocal condition number below 1e-12), naming D's size.
StateSpace inverse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                   const Eigen::MatrixXd& D);

}  // namespace engine::lti
