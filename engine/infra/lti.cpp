#include "engine/infra/lti.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace engine::lti {

namespace {

using cd = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

/// Sizes of (A, B, C, D) agree: A n x n, B n x m, C p x n, D p x m.
void check_sizes(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                 const Eigen::MatrixXd& D) {
  const auto n = A.rows();
  if (A.cols() != n || B.rows() != n || C.cols() != n || D.rows() != C.rows() ||
      D.cols() != B.cols())
    throw std::invalid_argument("state-space sizes do not agree: A " + dims(A) + ", B " + dims(B) +
                                ", C " + dims(C) + ", D " + dims(D) +
                                " (expected A n x n, B n x m, C p x n, D p x m)");
}

void check_siso(const Eigen::MatrixXd& B, const Eigen::MatrixXd& C, const char* what) {
  if (B.cols() != 1 || C.rows() != 1)
    throw std::invalid_argument(std::string(what) + " needs a single-input single-output model; got " +
                                std::to_string(B.cols()) + " inputs and " +
                                std::to_string(C.rows()) + " outputs");
}

Pole make_pole(cd p, double h) {
  Pole r{p, 0.0, 0.0};
  cd s = p;
  if (h > 0.0) {
    if (p == cd(0.0, 0.0)) {
      r.natural_frequency = kInf;
      r.damping = 1.0;
      return r;
    }
    s = std::log(p) / h;
  }
  r.natural_frequency = std::abs(s);
  r.damping = r.natural_frequency == 0.0 ? kNaN : -s.real() / r.natural_frequency;
  return r;
}

/// G(s) = C (sI - A)^-1 B + D for many s with one Hessenberg reduction of A.
class Evaluator {
 public:
  Evaluator(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
            const Eigen::MatrixXd& D)
      : D_(D) {
    const auto n = A.rows();
    if (n == 0) return;
    Eigen::HessenbergDecomposition<Eigen::MatrixXd> hess(A);
    H_ = hess.matrixH();
    const Eigen::MatrixXd Q = hess.matrixQ();
    QtB_ = (Q.transpose() * B).cast<cd>();
    CQ_ = (C * Q).cast<cd>();
    M_.resize(n, n);
    X_.resize(n, B.cols());
  }

  /// G(s); +inf entries when sI - A is exactly singular.
  Eigen::MatrixXcd operator()(cd s) {
    const auto n = H_.rows();
    if (n == 0) return D_.cast<cd>();
    M_ = -H_.cast<cd>();
    M_.diagonal().array() += s;
    X_ = QtB_;
    // Gaussian elimination with partial pivoting on the upper Hessenberg M: at column k only
    // rows k and k+1 hold nonzeros at or below the diagonal.
    for (Eigen::Index k = 0; k + 1 < n; ++k) {
      if (std::abs(M_(k + 1, k)) > std::abs(M_(k, k))) {
        M_.row(k).segment(k, n - k).swap(M_.row(k + 1).segment(k, n - k));
        X_.row(k).swap(X_.row(k + 1));
      }
      if (M_(k, k) == cd(0.0, 0.0)) return singular();
      const cd l = M_(k + 1, k) / M_(k, k);
      if (l != cd(0.0, 0.0)) {
        M_.row(k + 1).segment(k + 1, n - k - 1) -= l * M_.row(k).segment(k + 1, n - k - 1);
        X_.row(k + 1) -= l * X_.row(k);
      }
      M_(k + 1, k) = 0.0;
    }
    if (M_(n - 1, n - 1) == cd(0.0, 0.0)) return singular();
    M_.triangularView<Eigen::Upper>().solveInPlace(X_);
    return CQ_ * X_ + D_.cast<cd>();
  }

 private:
  Eigen::MatrixXcd singular() const {
    return Eigen::MatrixXcd::Constant(D_.rows(), D_.cols(), cd(kInf, 0.0));
  }

  Eigen::MatrixXd D_;
  Eigen::MatrixXd H_;
  Eigen::MatrixXcd QtB_, CQ_, M_, X_;
};

cd point(double w, double h) { return h > 0.0 ? std::polar(1.0, w * h) : cd(0.0, w); }

/// A root of f in [a, b] where f(a), f(b) have opposite signs: Illinois regula falsi, stopped when
/// the bracket is a few ulps wide.
double bracketed_root(const std::function<double(double)>& f, double a, double b, double fa,
                      double fb) {
  int side = 0;
  for (int it = 0; it < 200; ++it) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if ((fc < 0) == (fb < 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
    if (std::abs(b - a) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(b)) break;
  }
  return std::abs(fa) < std::abs(fb) ? a : b;
}

double wrap_phase_margin(double deg) {
  double pm = std::fmod(deg, 360.0);
  if (pm > 180.0) pm -= 360.0;
  if (pm <= -180.0) pm += 360.0;
  return pm;
}

/// Orthonormal basis of the Krylov subspace span{b, A b, A^2 b, ...} (Arnoldi with classical
/// Gram-Schmidt done twice); a new direction shorter than 1e-10 ||A||_F ends it.
Eigen::MatrixXd krylov_basis(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const auto n = A.rows();
  Eigen::MatrixXd V(n, 0);
  if (b.norm() == 0.0) return V;
  const double tol = 1e-10 * A.norm();
  Eigen::VectorXd v = b;
  for (Eigen::Index k = 0; k < n; ++k) {
    for (int pass = 0; pass < 2; ++pass) v -= V * (V.transpose() * v);
    const double nv = v.norm();
    if (nv == 0.0 || (k > 0 && nv <= tol)) break;
    V.conservativeResize(n, k + 1);
    V.col(k) = v / nv;
    v = A * V.col(k);
  }
  return V;
}

/// The DC gain of channel c (sI - A)^-1 b + d when the model has a pole at s = 0 (z = 1): the
/// channel is reduced to its controllable and observable part first (two Krylov bases), where
/// that pole survives only if the channel sees it.
double channel_dcgain(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::RowVectorXd& c,
                      double d, bool discrete) {
  const Eigen::MatrixXd V = krylov_basis(A, b);
  const Eigen::MatrixXd Ar = V.transpose() * A * V;
  const Eigen::RowVectorXd cr = c * V;
  const Eigen::MatrixXd W = krylov_basis(Ar.transpose(), cr.transpose());
  if (W.cols() == 0) return d;
  const Eigen::MatrixXd Am = W.transpose() * Ar * W;
  const Eigen::VectorXd bm = W.transpose() * (V.transpose() * b);
  const Eigen::RowVectorXd cm = cr * W;
  const Eigen::MatrixXd M = discrete ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(Am.rows(), Am.cols()) - Am)
                                     : Eigen::MatrixXd(-Am);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) return kInf;
  return (cm * lu.solve(bm))(0, 0) + d;
}

bool by_modulus(cd a, cd b) {
  if (std::abs(a) != std::abs(b)) return std::abs(a) < std::abs(b);
  return a.imag() < b.imag();
}

}  // namespace

std::vector<Pole> poles(const Eigen::MatrixXd& A, double h) {
  if (A.rows() != A.cols()) throw std::invalid_argument("poles: A must be square; got " + dims(A));
  std::vector<Pole> out;
  if (A.rows() == 0) return out;
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("poles: the eigenvalue iteration did not converge");
  for (Eigen::Index i = 0; i < A.rows(); ++i) out.push_back(make_pole(es.eigenvalues()(i), h));
  std::stable_sort(out.begin(), out.end(), [](const Pole& a, const Pole& b) {
    if (a.natural_frequency != b.natural_frequency) return a.natural_frequency < b.natural_frequency;
    return a.value.imag() < b.value.imag();
  });
  return out;
}

DcGain dcgain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
              const Eigen::MatrixXd& D, double h) {
  check_sizes(A, B, C, D);
  DcGain r;
  if (A.rows() == 0) {
    r.gain = D;
    return r;
  }
  // Continuous: G(0) = C (0 I - A)^-1 B + D; discrete: G(1) = C (I - A)^-1 B + D.
  const Eigen::MatrixXd M =
      h > 0.0 ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(A.rows(), A.cols()) - A) : Eigen::MatrixXd(-A);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) {
    r.singular = true;
    r.gain.resize(D.rows(), D.cols());
    for (Eigen::Index i = 0; i < D.rows(); ++i)
      for (Eigen::Index j = 0; j < D.cols(); ++j)
        r.gain(i, j) = channel_dcgain(A, B.col(j), C.row(i), D(i, j), h > 0.0);
    return r;
  }
  r.gain = C * lu.solve(B) + D;
  return r;
}

std::vector<Eigen::MatrixXcd> freqresp(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                       const std::vector<double>& w, double h) {
  check_sizes(A, B, C, D);
  Evaluator G(A, B, C, D);
  std::vector<Eigen::MatrixXcd> out;
  out.reserve(w.size());
  for (double wk : w) out.push_back(G(point(wk, h)));
  return out;
}

Discrete c2d_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double h) {
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("c2d_zoh: the sample time must be positive and finite; got " +
                                std::to_string(h));
  const auto n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n)
    throw std::invalid_argument("c2d_zoh: sizes do not agree: A " + dims(A) + ", B " + dims(B));
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = A * h;
  M.topRightCorner(n, m) = B * h;
  const Eigen::MatrixXd E = M.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

std::vector<Eigen::MatrixXd> step(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                  const Eigen::MatrixXd& C, const Eigen::MatrixXd& D,
                                  const std::vector<double>& t, double h) {
  check_sizes(A, B, C, D);
  std::vector<Eigen::MatrixXd> out;
  out.reserve(t.size());
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(A.rows(), B.cols());  // one state column per input
  double t_prev = 0.0;
  long k_prev = 0;
  double dt_prev = 0.0;
  Discrete d;
  for (double tk : t) {
    if (!(tk >= t_prev) || !std::isfinite(tk))
      throw std::invalid_argument("step: times must be finite, >= 0 and ascending; got " +
                                  std::to_string(tk) + " after " + std::to_string(t_prev));
    if (h > 0.0) {
      const long k = static_cast<long>(std::floor(tk / h + 1e-9));  // 1e-9: t = k h up to rounding
      for (; k_prev < k; ++k_prev) X = A * X + B;
    } else if (tk > t_prev && A.rows() > 0) {
      const double dt = tk - t_prev;
      if (std::abs(dt - dt_prev) > 4 * std::numeric_limits<double>::epsilon() * dt) {
        d = c2d_zoh(A, B, dt);
        dt_prev = dt;
      }
      X = d.A * X + d.B;
    }
    t_prev = tk;
    out.push_back(C * X + D);
  }
  return out;
}

Margins margins(const std::function<std::complex<double>(double)>& L, const std::vector<double>& w) {
  Margins r;
  const auto log_mag = [&](double x) { return std::log(std::abs(L(x))); };
  const auto imag = [&](double x) { return L(x).imag(); };
  std::vector<cd> Lw(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) Lw[i] = L(w[i]);

  const auto add_phase = [&](double x) {
    const cd v = L(x);
    if (!(v.real() < 0.0) || !std::isfinite(std::abs(v))) return;  // Im L = 0 through 0 or a pole
    for (const Crossover& c : r.phase_crossovers)
      if (std::abs(c.frequency - x) <= 1e-12 * x) return;  // the same one from a grid point
    r.phase_crossovers.push_back({x, 1.0 / std::abs(v)});
  };
  const auto add_gain = [&](double x) {
    const cd v = L(x);
    r.gain_crossovers.push_back({x, wrap_phase_margin(180.0 + std::arg(v) * 180.0 / std::numbers::pi)});
  };
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double fi = std::log(std::abs(Lw[i])), gi = Lw[i].imag();
    if (fi == 0.0) add_gain(w[i]);
    if (gi == 0.0) add_phase(w[i]);
    if (i + 1 == w.size()) break;
    const double fj = std::log(std::abs(Lw[i + 1])), gj = Lw[i + 1].imag();
    if (std::isfinite(fi) && std::isfinite(fj) && fi * fj < 0.0)
      add_gain(bracketed_root(log_mag, w[i], w[i + 1], fi, fj));
    if (std::isfinite(gi) && std::isfinite(gj) && gi * gj < 0.0)
      add_phase(bracketed_root(imag, w[i], w[i + 1], gi, gj));
  }

  r.gain_margin = kInf;
  r.phase_crossover = kNaN;
  for (const Crossover& c : r.phase_crossovers)
    if (std::isnan(r.phase_crossover) || std::abs(std::log(c.margin)) < std::abs(std::log(r.gain_margin))) {
      r.gain_margin = c.margin;
      r.phase_crossover = c.frequency;
    }
  r.phase_margin = kInf;
  r.gain_crossover = kNaN;
  for (const Crossover& c : r.gain_crossovers)
    if (std::isnan(r.gain_crossover) || std::abs(c.margin) < std::abs(r.phase_margin)) {
      r.phase_margin = c.margin;
      r.gain_crossover = c.frequency;
    }
  return r;
}

std::vector<double> default_grid(const Eigen::MatrixXd& A, double h) {
  double lo = kInf, hi = 0.0;
  for (const Pole& p : poles(A, h))
    if (p.natural_frequency > 0.0 && std::isfinite(p.natural_frequency)) {
      lo = std::min(lo, p.natural_frequency);
      hi = std::max(hi, p.natural_frequency);
    }
  if (!std::isfinite(lo)) lo = hi = 1.0;
  lo *= 1e-3;
  hi = h > 0.0 ? std::numbers::pi / h : hi * 1e3;
  lo = std::min(lo, 1e-3 * hi);
  constexpr int kPerDecade = 200;
  const double decades = std::log10(hi / lo);
  const int n = std::max(2, static_cast<int>(std::ceil(decades * kPerDecade)) + 1);
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = lo * std::pow(10.0, decades * i / (n - 1));
  w.back() = hi;
  return w;
}

Margins margins(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                const Eigen::MatrixXd& D, double h) {
  check_sizes(A, B, C, D);
  check_siso(B, C, "margins");
  Evaluator G(A, B, C, D);
  const double nyquist = h > 0.0 ? std::numbers::pi / h : 0.0;
  // At the Nyquist frequency z = -1 exactly, where L is real: e^{j pi} would leave a rounding
  // imaginary part whose sign decides nothing.
  const auto L = [&](double w) { return G(h > 0.0 && w == nyquist ? cd(-1.0, 0.0) : point(w, h))(0, 0); };
  return margins(L, default_grid(A, h));
}

std::vector<std::complex<double>> zeros(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::MatrixXd& C, const Eigen::MatrixXd& D) {
  check_sizes(A, B, C, D);
  check_siso(B, C, "zeros");
  const auto n = A.rows();
  std::vector<cd> out;
  if (n == 0) return out;
  Eigen::MatrixXd M(n + 1, n + 1), N = Eigen::MatrixXd::Zero(n + 1, n + 1);
  M << A, B, C, D;
  N.topLeftCorner(n, n).setIdentity();
  // A transfer function that is identically zero makes the pencil singular (det(M - lambda N) = 0
  // for every lambda) and QZ returns arbitrary values: the pencil is singular when it loses rank
  // at an arbitrary point, then there are no zeros to report.
  const cd probe = cd(0.7548776662, 0.5698402910) * (1.0 + A.norm());
  Eigen::FullPivLU<Eigen::MatrixXcd> at_probe(M.cast<cd>() - probe * N.cast<cd>());
  if (!at_probe.isInvertible()) return out;
  Eigen::GeneralizedEigenSolver<Eigen::MatrixXd> ges(M, N, false);
  if (ges.info() != Eigen::Success) throw std::runtime_error("zeros: the QZ iteration did not converge");
  const double tol = 1e-10 * std::sqrt(static_cast<double>(n));
  for (Eigen::Index i = 0; i <= n; ++i) {
    const double beta = ges.betas()(i);
    if (std::abs(beta) > tol) out.push_back(ges.alphas()(i) / beta);
  }
  std::stable_sort(out.begin(), out.end(), by_modulus);
  return out;
}

StateSpace inverse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                   const Eigen::MatrixXd& D) {
  check_sizes(A, B, C, D);
  if (D.rows() != D.cols() || D.rows() == 0)
    throw std::invalid_argument("the inverse system needs a square D (as many outputs as inputs); "
                                "got D " + dims(D));
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(D);
  if (!(lu.rcond() >= 1e-12))
    throw std::invalid_argument("the inverse system needs an invertible D; D " + dims(D) +
                                " is singular (reciprocal condition number " +
                                std::to_string(lu.rcond()) + ")");
  StateSpace s;
  s.D = lu.inverse();
  s.B = B * s.D;
  s.C = -s.D * C;
  s.A = A + B * s.C;
  return s;
}

}  // namespace engine::lti
