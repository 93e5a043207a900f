// engine::lti against closed forms (second-order poles and frequency response, first-order ZOH,
// the margins of K/(s(s+1)(s+2)), zeros of a known transfer function) and against scipy.signal
// (lti_scipy_reference.py, run by the last case).
//
// Tolerances: closed forms are compared at 1e-12 relative (kRoundoff): every quantity is a few
// well-conditioned floating-point operations (2x2 eigenvalues, a Hessenberg solve of a 2- or
// 3-state system, a 2x2 matrix exponential) away from the formula, so rounding is ~1e-15 and
// 1e-12 leaves room for the eigenvalue iteration. Margins refined by the root search are
// compared at 1e-10 relative: the root is found to a few ulps of w, but |L| and Im L near the
// root are themselves computed to ~1e-15 relative, which moves a simple root by about that over
// the slope. The scipy comparison is at 1e-10 relative, the accuracy the analysis tools promise.
#include "engine/infra/lti.h"
#include "tests/support/shell.h"
#include "tests/support/tolerances.h"

#include <Eigen/LU>
#include <doctest/doctest.h>

#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using cd = std::complex<double>;
using Eigen::MatrixXd;
using engine::lti::Pole;

constexpr double kRel = 1e-12;

bool close(cd a, cd b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(b), 1e-300); }
bool close(double a, double b, double rel) { return std::abs(a - b) <= rel * std::abs(b); }

/// x' = [[0, 1], [-wn^2, -2 zeta wn]] x + [0; 1] u, y = [wn^2, 0] x: wn^2/(s^2 + 2 zeta wn s + wn^2).
struct SecondOrder {
  double zeta, wn;
  MatrixXd A() const { return (MatrixXd(2, 2) << 0, 1, -wn * wn, -2 * zeta * wn).finished(); }
  MatrixXd B() const { return (MatrixXd(2, 1) << 0, 1).finished(); }
  MatrixXd C() const { return (MatrixXd(1, 2) << wn * wn, 0).finished(); }
  MatrixXd D() const { return MatrixXd::Zero(1, 1); }
  cd G(cd s) const { return wn * wn / (s * s + 2 * zeta * wn * s + wn * wn); }
};

/// K/(s(s+1)(s+2)) = K/(s^3 + 3 s^2 + 2 s) in controllable canonical form.
struct ThirdOrderLoop {
  double K;
  MatrixXd A() const { return (MatrixXd(3, 3) << 0, 1, 0, 0, 0, 1, 0, -2, -3).finished(); }
  MatrixXd B() const { return (MatrixXd(3, 1) << 0, 0, 1).finished(); }
  MatrixXd C() const { return (MatrixXd(1, 3) << K, 0, 0).finished(); }
  MatrixXd D() const { return MatrixXd::Zero(1, 1); }
};

}  // namespace

TEST_CASE("lti::poles: a second-order system's poles, damping ratio and natural frequency") {
  const SecondOrder sys{0.3, 5.0};
  const auto p = engine::lti::poles(sys.A());
  REQUIRE(p.size() == 2);
  const double wd = sys.wn * std::sqrt(1 - sys.zeta * sys.zeta);
  CHECK(close(p[0].value, cd(-sys.zeta * sys.wn, -wd), kRel));  // negative imaginary part first
  CHECK(close(p[1].value, cd(-sys.zeta * sys.wn, wd), kRel));
  for (const Pole& q : p) {
    CHECK(close(q.damping, sys.zeta, kRel));
    CHECK(close(q.natural_frequency, sys.wn, kRel));
  }
}

TEST_CASE("lti::poles: sorted by natural frequency, a pole at the origin has wn = 0, zeta NaN") {
  const MatrixXd A = (MatrixXd(3, 3) << -4, 0, 0, 0, 0, 0, 0, 0, 1).finished();
  const auto p = engine::lti::poles(A);
  REQUIRE(p.size() == 3);
  CHECK(p[0].value == cd(0, 0));
  CHECK(p[0].natural_frequency == 0.0);
  CHECK(std::isnan(p[0].damping));
  CHECK(p[1].value == cd(1, 0));
  CHECK(p[1].damping == -1.0);  // unstable real pole
  CHECK(p[2].value == cd(-4, 0));
  CHECK(p[2].damping == 1.0);
  CHECK(p[2].natural_frequency == 4.0);
}

TEST_CASE("lti::poles: discrete poles are damped through s = log(z)/h") {
  // z = e^{s h} for s = -1.5 +- 4j, h = 0.1: the damping and natural frequency of s come back.
  const double h = 0.1;
  const cd s(-1.5, 4.0);
  const cd z = std::exp(s * h);
  const MatrixXd A = (MatrixXd(2, 2) << z.real(), z.imag(), -z.imag(), z.real()).finished();
  const auto p = engine::lti::poles(A, h);
  REQUIRE(p.size() == 2);
  for (const Pole& q : p) {
    CHECK(close(q.natural_frequency, std::abs(s), kRel));
    CHECK(close(q.damping, 1.5 / std::abs(s), kRel));
  }
  CHECK(close(p[1].value, z, kRel));
  // A deadbeat pole z = 0: wn = inf, zeta = 1 (MATLAB's damp gives the same).
  const auto p0 = engine::lti::poles(MatrixXd::Zero(1, 1), h);
  CHECK(std::isinf(p0[0].natural_frequency));
  CHECK(p0[0].damping == 1.0);
}

TEST_CASE("lti::freqresp: a second-order system against its transfer function") {
  const SecondOrder sys{0.2, 3.0};
  const std::vector<double> w{0.0, 0.01, 1.0, 2.9, 3.0, 3.1, 30.0, 1e4};
  const auto G = engine::lti::freqresp(sys.A(), sys.B(), sys.C(), sys.D(), w);
  REQUIRE(G.size() == w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    INFO("w = " << w[k] << ": " << G[k](0, 0) << " vs " << sys.G(cd(0, w[k])));
    REQUIRE(G[k].rows() == 1);
    REQUIRE(G[k].cols() == 1);
    CHECK(close(G[k](0, 0), sys.G(cd(0, w[k])), kRel));
  }
}

TEST_CASE("lti::freqresp: a MIMO model against a dense LU solve at each frequency") {
  // The Hessenberg route against (jwI - A)^-1 B by Eigen's dense LU, for a 6-state model with
  // 2 inputs, 3 outputs and a D term; A is not Hessenberg, so Q matters.
  MatrixXd A(6, 6);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) A(i, j) = std::sin(1.0 + 3 * i + 7 * j) - (i == j ? 2.5 : 0.0);
  MatrixXd B(6, 2), C(3, 6), D(3, 2);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 2; ++j) B(i, j) = std::cos(0.5 + i + 2 * j);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 6; ++j) C(i, j) = std::cos(2.0 + 5 * i - j);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) D(i, j) = 0.1 * (i + 1) - 0.2 * j;
  const std::vector<double> w{0.0, 0.3, 1.7, 10.0};
  for (double h : {0.0, 0.05}) {
    const auto G = engine::lti::freqresp(A, B, C, D, w, h);
    for (std::size_t k = 0; k < w.size(); ++k) {
      const cd s = h > 0 ? std::exp(cd(0, w[k] * h)) : cd(0, w[k]);
      const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(6, 6) - A.cast<cd>();
      const Eigen::MatrixXcd ref = C.cast<cd>() * M.partialPivLu().solve(B.cast<cd>()) + D.cast<cd>();
      INFO("h = " << h << ", w = " << w[k]);
      CHECK((G[k] - ref).norm() <= 1e-12 * ref.norm());
    }
  }
}

TEST_CASE("lti::freqresp: a discrete first-order system b/(z - a)") {
  const double a = 0.7, b = 0.4, h = 0.25;
  const MatrixXd A = MatrixXd::Constant(1, 1, a), B = MatrixXd::Constant(1, 1, b);
  const MatrixXd C = MatrixXd::Ones(1, 1), D = MatrixXd::Zero(1, 1);
  const std::vector<double> w{0.0, 1.0, 6.0, std::numbers::pi / h};
  const auto G = engine::lti::freqresp(A, B, C, D, w, h);
  for (std::size_t k = 0; k < w.size(); ++k)
    CHECK(close(G[k](0, 0), b / (std::exp(cd(0, w[k] * h)) - a), kRel));
}

TEST_CASE("lti::freqresp: at a pole on the imaginary axis the response is +inf") {
  const ThirdOrderLoop loop{1.0};  // a pole at s = 0
  const auto G = engine::lti::freqresp(loop.A(), loop.B(), loop.C(), loop.D(), {0.0, 1.0});
  CHECK(std::isinf(G[0](0, 0).real()));
  CHECK(std::isfinite(std::abs(G[1](0, 0))));
}

TEST_CASE("lti::dcgain: continuous, discrete, and a pole at s = 0 / z = 1") {
  const SecondOrder sys{0.4, 2.0};
  const auto g = engine::lti::dcgain(sys.A(), sys.B(), sys.C(), sys.D());
  CHECK_FALSE(g.singular);
  CHECK(close(g.gain(0, 0), 1.0, kRel));

  const MatrixXd a = MatrixXd::Constant(1, 1, 0.6), b = MatrixXd::Constant(1, 1, 2.0);
  const MatrixXd c = MatrixXd::Constant(1, 1, 3.0), d = MatrixXd::Constant(1, 1, -1.0);
  const auto gd = engine::lti::dcgain(a, b, c, d, 0.1);
  CHECK(close(gd.gain(0, 0), 3.0 * 2.0 / (1 - 0.6) - 1.0, kRel));  // C (1 - a)^-1 B + D
  const auto gc = engine::lti::dcgain(a, b, c, d);
  CHECK(close(gc.gain(0, 0), -3.0 * 2.0 / 0.6 - 1.0, kRel));  // -C a^-1 B + D

  const ThirdOrderLoop loop{1.0};  // an integrator
  const auto gi = engine::lti::dcgain(loop.A(), loop.B(), loop.C(), loop.D());
  CHECK(gi.singular);
  CHECK(std::isinf(gi.gain(0, 0)));
  const auto gz = engine::lti::dcgain(MatrixXd::Ones(1, 1), b, c, d, 0.1);  // z = 1
  CHECK(gz.singular);
  CHECK(std::isinf(gz.gain(0, 0)));
}

TEST_CASE("lti::c2d_zoh: first order, an integrator and a double integrator") {
  const double h = 0.1;
  {
    const double a = -2.0, b = 3.0;
    const auto d = engine::lti::c2d_zoh(MatrixXd::Constant(1, 1, a), MatrixXd::Constant(1, 1, b), h);
    CHECK(close(d.A(0, 0), std::exp(a * h), kRel));
    CHECK(close(d.B(0, 0), (std::exp(a * h) - 1) / a * b, kRel));
  }
  {
    const auto d = engine::lti::c2d_zoh(MatrixXd::Zero(1, 1), MatrixXd::Constant(1, 1, 3.0), h);
    CHECK(close(d.A(0, 0), 1.0, kRel));
    CHECK(close(d.B(0, 0), 3.0 * h, kRel));
  }
  {
    const MatrixXd A = (MatrixXd(2, 2) << 0, 1, 0, 0).finished();
    const MatrixXd B = (MatrixXd(2, 1) << 0, 1).finished();
    const auto d = engine::lti::c2d_zoh(A, B, h);
    CHECK_NEAR(d.A, (MatrixXd(2, 2) << 1, h, 0, 1).finished(), tests::kRoundoff);
    CHECK_NEAR(d.B, (MatrixXd(2, 1) << h * h / 2, h).finished(), tests::kRoundoff);
  }
  CHECK_THROWS_AS(engine::lti::c2d_zoh(MatrixXd::Zero(1, 1), MatrixXd::Zero(1, 1), 0.0),
                  std::invalid_argument);
}

TEST_CASE("lti::margins: K/(s(s+1)(s+2)) has its phase crossover at sqrt(2) and GM = 6/K") {
  for (double K : {0.5, 2.0, 4.0, 10.0}) {  // K = 10: an unstable loop, GM < 1 and PM < 0
    const ThirdOrderLoop loop{K};
    const auto m = engine::lti::margins(loop.A(), loop.B(), loop.C(), loop.D());
    INFO("K = " << K);
    CHECK(close(m.phase_crossover, std::sqrt(2.0), 1e-10));
    CHECK(close(m.gain_margin, 6.0 / K, 1e-10));
    // Gain crossover: w^2 (w^2 + 1)(w^2 + 4) = K^2, a cubic in u = w^2 solved here by Newton.
    double u = 1.0;
    for (int i = 0; i < 100; ++i) u -= (u * u * u + 5 * u * u + 4 * u - K * K) / (3 * u * u + 10 * u + 4);
    const double wc = std::sqrt(u);
    const double pm = 90.0 - (std::atan(wc) + std::atan(wc / 2)) * 180.0 / std::numbers::pi;
    CHECK(close(m.gain_crossover, wc, 1e-10));
    CHECK(close(m.phase_margin, pm, 1e-10));
    CHECK(m.gain_crossovers.size() == 1);
    CHECK(m.phase_crossovers.size() == 1);
  }
}

TEST_CASE("lti::margins: infinite margins are reported as such") {
  // 0.5/(s + 1): |L| < 1 everywhere and the phase never reaches -180 deg.
  const MatrixXd A = MatrixXd::Constant(1, 1, -1.0), B = MatrixXd::Ones(1, 1);
  const MatrixXd C = MatrixXd::Constant(1, 1, 0.5), D = MatrixXd::Zero(1, 1);
  const auto m = engine::lti::margins(A, B, C, D);
  CHECK(std::isinf(m.gain_margin));
  CHECK(std::isnan(m.phase_crossover));
  CHECK(std::isinf(m.phase_margin));
  CHECK(std::isnan(m.gain_crossover));
}

TEST_CASE("lti::margins: a discrete loop K/(z - 0.5) crosses -180 deg at the Nyquist frequency") {
  // L(-1) = -K/1.5: GM = 1.5/K at w = pi/h. Im L < 0 on the whole open interval, so only the
  // evaluation at z = -1 exactly finds this crossover.
  const double K = 0.6, h = 0.2;
  const MatrixXd A = MatrixXd::Constant(1, 1, 0.5), B = MatrixXd::Ones(1, 1);
  const MatrixXd C = MatrixXd::Constant(1, 1, K), D = MatrixXd::Zero(1, 1);
  const auto m = engine::lti::margins(A, B, C, D, h);
  CHECK(close(m.gain_margin, 1.5 / K, kRel));
  CHECK(close(m.phase_crossover, std::numbers::pi / h, kRel));
  // |L| = 1 where |e^{jth} - 0.5|^2 = 1.25 - cos th = K^2; PM = 180 - arg(e^{jth} - 0.5).
  const double th = std::acos(1.25 - K * K);
  CHECK(close(m.gain_crossover, th / h, 1e-10));
  CHECK(close(m.phase_margin, 180.0 - std::arg(std::exp(cd(0, th)) - 0.5) * 180.0 / std::numbers::pi, 1e-10));
}

TEST_CASE("lti::margins over a grid: a loop given as a function") {
  // L(jw) = 2 e^{-jw}/(jw + 1): a delay the state-space route cannot express. Gain crossover at
  // |L| = 1: w = sqrt(3); the phase margin is 180 - w - atan(w) in degrees.
  const auto L = [](double w) { return 2.0 * std::exp(cd(0, -w)) / cd(1, w); };
  std::vector<double> w;
  for (int i = 0; i <= 400; ++i) w.push_back(1e-2 * std::pow(10.0, 3.0 * i / 400));
  const auto m = engine::lti::margins(L, w);
  const double wc = std::sqrt(3.0);
  CHECK(close(m.gain_crossover, wc, 1e-10));
  CHECK(close(m.phase_margin, 180.0 - (wc + std::atan(wc)) * 180.0 / std::numbers::pi, 1e-10));
  CHECK(m.phase_crossovers.size() >= 2);  // the delay winds the phase past -180 deg repeatedly
  // The reported gain margin is the one closest to instability: the first crossover,
  // w + atan(w) = pi (Newton here), where |L| = 2/sqrt(1 + w^2) is largest.
  double w1 = 2.0;
  for (int i = 0; i < 100; ++i) w1 -= (w1 + std::atan(w1) - std::numbers::pi) / (1 + 1 / (1 + w1 * w1));
  CHECK(close(m.phase_crossover, w1, 1e-10));
  CHECK(close(m.gain_margin, std::sqrt(1 + w1 * w1) / 2, 1e-10));
}

TEST_CASE("lti::zeros: (s + 3)/((s + 1)(s + 2)) and the same plus 1") {
  const MatrixXd A = (MatrixXd(2, 2) << 0, 1, -2, -3).finished();
  const MatrixXd B = (MatrixXd(2, 1) << 0, 1).finished();
  const MatrixXd C = (MatrixXd(1, 2) << 3, 1).finished();
  const auto z = engine::lti::zeros(A, B, C, MatrixXd::Zero(1, 1));
  REQUIRE(z.size() == 1);
  CHECK(close(z[0], cd(-3, 0), kRel));
  // + 1: (s^2 + 4 s + 5)/(s^2 + 3 s + 2), zeros -2 -+ j.
  const auto z1 = engine::lti::zeros(A, B, C, MatrixXd::Ones(1, 1));
  REQUIRE(z1.size() == 2);
  CHECK(close(z1[0], cd(-2, -1), kRel));
  CHECK(close(z1[1], cd(-2, 1), kRel));
  // 1/(s^2 + 3 s + 2): no finite zero.
  CHECK(engine::lti::zeros(A, B, (MatrixXd(1, 2) << 1, 0).finished(), MatrixXd::Zero(1, 1)).empty());
  // G = 0 (C = 0, D = 0): the pencil is singular, no zeros rather than QZ's arbitrary values.
  CHECK(engine::lti::zeros(A, B, MatrixXd::Zero(1, 2), MatrixXd::Zero(1, 1)).empty());
  // An uncontrollable mode at -5 is an invariant zero: (s + 3)/((s + 1)(s + 2)) plus x3' = -5 x3.
  MatrixXd A3 = MatrixXd::Zero(3, 3);
  A3.topLeftCorner(2, 2) = A;
  A3(2, 2) = -5;
  const auto z3 = engine::lti::zeros(A3, (MatrixXd(3, 1) << 0, 1, 0).finished(),
                                     (MatrixXd(1, 3) << 3, 1, 1).finished(), MatrixXd::Zero(1, 1));
  REQUIRE(z3.size() == 2);
  CHECK(close(z3[0], cd(-3, 0), kRel));
  CHECK(close(z3[1], cd(-5, 0), kRel));
}

namespace {

/// "name rows cols v..." lines of lti_scipy_reference.py; other lines are ignored.
std::map<std::string, MatrixXd> parse_reference(const std::string& text) {
  std::map<std::string, MatrixXd> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string name;
    Eigen::Index rows = 0, cols = 0;
    if (!(in >> name >> rows >> cols) || rows <= 0 || cols <= 0) continue;
    MatrixXd M(rows, cols);
    bool ok = true;
    for (Eigen::Index i = 0; i < rows && ok; ++i)
      for (Eigen::Index j = 0; j < cols && ok; ++j) ok = static_cast<bool>(in >> M(i, j));
    if (ok) out[name] = M;
  }
  return out;
}

std::vector<cd> complex_row(const std::map<std::string, MatrixXd>& ref, const std::string& name) {
  const MatrixXd& re = ref.at(name + "_re");
  const MatrixXd& im = ref.at(name + "_im");
  std::vector<cd> v;
  for (Eigen::Index k = 0; k < re.cols(); ++k) v.emplace_back(re(0, k), im(0, k));
  return v;
}

/// Every reference value has a computed one within `rel` (a conjugate pair's order may differ).
bool same_set(const std::vector<cd>& got, const std::vector<cd>& ref, double rel) {
  if (got.size() != ref.size()) return false;
  for (cd r : ref) {
    bool found = false;
    for (cd g : got) found = found || close(g, r, rel);
    if (!found) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("lti: a 4-state MIMO model against scipy.signal (freqresp, cont2discrete, ss2zpk)") {
  const std::string python = "/usr/bin/python3";
  if (tests::run_shell(python + " -c 'import scipy.signal'").status != 0) {
    MESSAGE("skipped: " << python << " with scipy is not available");
    return;
  }
  const auto run = tests::run_shell(python + " " BLOCKSIM_SOURCE_DIR "/tests/engine/lti_scipy_reference.py");
  INFO(run.out);
  REQUIRE(run.status == 0);
  const auto ref = parse_reference(run.out);
  REQUIRE(ref.count("poles_re") == 1);
  const MatrixXd &A = ref.at("A"), &B = ref.at("B"), &C = ref.at("C"), &D = ref.at("D");
  const double h = ref.at("h")(0, 0);
  const MatrixXd& wm = ref.at("w");
  const std::vector<double> w(wm.data(), wm.data() + wm.size());
  // 1e-10 relative: scipy goes through the transfer function's polynomial coefficients, which
  // costs a few digits against the state-space route; both agree far inside this bound.
  constexpr double kScipy = 1e-10;

  const auto d = engine::lti::c2d_zoh(A, B, h);
  CHECK_NEAR(d.A, ref.at("Ad"), tests::Tol{0.0, kScipy});
  CHECK_NEAR(d.B, ref.at("Bd"), tests::Tol{kScipy * ref.at("Bd").cwiseAbs().maxCoeff(), 0.0});

  const auto G = engine::lti::freqresp(A, B, C, D, w);
  const auto Gd = engine::lti::freqresp(d.A, d.B, C, D, w, h);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      const std::string ch = std::to_string(i) + "_" + std::to_string(j);
      const auto g = complex_row(ref, "G_" + ch), gd = complex_row(ref, "Gd_" + ch);
      for (std::size_t k = 0; k < w.size(); ++k) {
        INFO("channel " << ch << ", w = " << w[k]);
        CHECK(close(G[k](i, j), g[k], kScipy));
        CHECK(close(Gd[k](i, j), gd[k], kScipy));
      }
    }

  std::vector<cd> p;
  for (const Pole& q : engine::lti::poles(A)) p.push_back(q.value);
  CHECK(same_set(p, complex_row(ref, "poles"), kScipy));
  CHECK(same_set(engine::lti::zeros(A, B.col(0), C.row(0), D.block(0, 0, 1, 1)),
                 complex_row(ref, "zeros_0_0"), kScipy));
  CHECK(close(engine::lti::dcgain(A, B, C, D).gain(0, 0), ref.at("dcgain_0_0")(0, 0), kScipy));
}

TEST_CASE("lti::dcgain: a pole at s = 0 makes only the channels that see it infinite") {
  // x1' = u1 (an integrator), x2' = -x2 + u1 + u2; y1 = x1 + x2, y2 = x2.
  // G = [[1/s + 1/(s+1), 1/(s+1)], [1/(s+1), 1/(s+1)]]: only y1 <- u1 sees the pole at 0.
  const MatrixXd A = (MatrixXd(2, 2) << 0, 0, 0, -1).finished();
  const MatrixXd B = (MatrixXd(2, 2) << 1, 0, 1, 1).finished();
  const MatrixXd C = (MatrixXd(2, 2) << 1, 1, 0, 1).finished();
  const MatrixXd D = (MatrixXd(2, 2) << 0, 0.5, 0, 0).finished();
  const auto g = engine::lti::dcgain(A, B, C, D);
  CHECK(g.singular);
  CHECK(std::isinf(g.gain(0, 0)));
  CHECK(close(g.gain(0, 1), 1.5, kRel));
  CHECK(close(g.gain(1, 0), 1.0, kRel));
  CHECK(close(g.gain(1, 1), 1.0, kRel));
  // Discrete: z = 1 uncontrollable from the input: x1[k+1] = x1[k], x2[k+1] = 0.5 x2[k] + u.
  const MatrixXd Ad = (MatrixXd(2, 2) << 1, 0, 0, 0.5).finished();
  const auto gd = engine::lti::dcgain(Ad, (MatrixXd(2, 1) << 0, 1).finished(),
                                      (MatrixXd(1, 2) << 1, 1).finished(), MatrixXd::Zero(1, 1), 0.1);
  CHECK(gd.singular);
  CHECK(close(gd.gain(0, 0), 2.0, kRel));  // 1/(1 - 0.5)
}

TEST_CASE("lti: sizes that do not agree and a MIMO model where SISO is needed are refused") {
  const MatrixXd A = MatrixXd::Identity(2, 2) * -1.0, B = MatrixXd::Ones(2, 2), C = MatrixXd::Ones(1, 2);
  CHECK_THROWS_AS(engine::lti::freqresp(A, MatrixXd::Ones(3, 1), C, MatrixXd::Zero(1, 1), {1.0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(engine::lti::dcgain(A, B, C, MatrixXd::Zero(1, 1)), std::invalid_argument);
  CHECK_THROWS_AS(engine::lti::margins(A, B, C, MatrixXd::Zero(1, 2)), std::invalid_argument);
  CHECK_THROWS_AS(engine::lti::zeros(A, B, C, MatrixXd::Zero(1, 2)), std::invalid_argument);
  CHECK_THROWS_AS(engine::lti::poles(MatrixXd::Ones(2, 3)), std::invalid_argument);
}

TEST_CASE("lti::step: first and second order against their closed forms, and a discrete model") {
  // Values are O(1); a 200-step recursion accumulates rounding of ~200 eps: 1e-12 absolute.
  const tests::Tol tol{1e-12, 0.0};
  std::vector<double> t;
  for (int k = 0; k <= 200; ++k) t.push_back(0.01 * k);
  {
    const auto y = engine::lti::step(MatrixXd::Constant(1, 1, -2.0), MatrixXd::Constant(1, 1, 3.0),
                                     MatrixXd::Ones(1, 1), MatrixXd::Zero(1, 1), t);
    REQUIRE(y.size() == t.size());
    for (std::size_t k = 0; k < t.size(); ++k) CHECK_NEAR(y[k](0, 0), 1.5 * (1 - std::exp(-2 * t[k])), tol);
  }
  {
    const SecondOrder sys{0.3, 5.0};
    const double wd = sys.wn * std::sqrt(1 - sys.zeta * sys.zeta);
    const auto y = engine::lti::step(sys.A(), sys.B(), sys.C(), sys.D(), t);
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double ref = 1 - std::exp(-sys.zeta * sys.wn * t[k]) *
                                 (std::cos(wd * t[k]) + sys.zeta / std::sqrt(1 - sys.zeta * sys.zeta) * std::sin(wd * t[k]));
      CHECK_NEAR(y[k](0, 0), ref, tol);
    }
  }
  {
    // x[k+1] = 0.5 x[k] + u, y = x + 0.25 u: y[k] = 2 (1 - 0.5^k) + 0.25, held between samples.
    const double h = 0.1;
    const auto y = engine::lti::step(MatrixXd::Constant(1, 1, 0.5), MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1),
                                     MatrixXd::Constant(1, 1, 0.25), {0.0, 0.1, 0.25, 0.3, 1.0}, h);
    const std::vector<double> k{0, 1, 2, 3, 10};
    for (std::size_t i = 0; i < k.size(); ++i) CHECK_NEAR(y[i](0, 0), 2 * (1 - std::pow(0.5, k[i])) + 0.25, tol);
  }
  CHECK_THROWS_AS(engine::lti::step(MatrixXd::Zero(1, 1), MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1),
                                    MatrixXd::Zero(1, 1), {1.0, 0.5}),
                  std::invalid_argument);
}

TEST_CASE("lti::inverse: (s + 3)/(s + 1) inverts to (s + 1)/(s + 3), a 2x2 model to G^-1") {
  // (s + 3)/(s + 1) = 1 + 2/(s + 1): A = -1, B = 1, C = 2, D = 1; its inverse 1 - 2/(s + 3).
  const auto inv = engine::lti::inverse(MatrixXd::Constant(1, 1, -1.0), MatrixXd::Ones(1, 1),
                                        MatrixXd::Constant(1, 1, 2.0), MatrixXd::Ones(1, 1));
  CHECK(close(inv.A(0, 0), -3.0, kRel));
  CHECK(close(inv.B(0, 0), 1.0, kRel));
  CHECK(close(inv.C(0, 0), -2.0, kRel));
  CHECK(close(inv.D(0, 0), 1.0, kRel));
  // A 2-state, 2x2 model: G^-1(jw) G(jw) = I at several frequencies (a few 2x2 solves: 1e-12).
  const MatrixXd A = (MatrixXd(2, 2) << -1, 2, -3, -4).finished();
  const MatrixXd B = (MatrixXd(2, 2) << 1, 0, 0.5, 2).finished();
  const MatrixXd C = (MatrixXd(2, 2) << 1, 1, 0, 3).finished();
  const MatrixXd D = (MatrixXd(2, 2) << 2, 0.5, -1, 1).finished();
  const auto gi = engine::lti::inverse(A, B, C, D);
  const std::vector<double> w{0.0, 0.3, 1.0, 7.0};
  const auto G = engine::lti::freqresp(A, B, C, D, w), Gi = engine::lti::freqresp(gi.A, gi.B, gi.C, gi.D, w);
  for (std::size_t k = 0; k < w.size(); ++k) {
    const Eigen::MatrixXcd I = Gi[k] * G[k];
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) CHECK(std::abs(I(i, j) - (i == j ? 1.0 : 0.0)) < 1e-12);
  }
  // A singular or non-square D is refused.
  CHECK_THROWS_AS(engine::lti::inverse(A, B, C, MatrixXd::Zero(2, 2)), std::invalid_argument);
  CHECK_THROWS_AS(engine::lti::inverse(A, B.leftCols(1), C, D.leftCols(1)), std::invalid_argument);
}
