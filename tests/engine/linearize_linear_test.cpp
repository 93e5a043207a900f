// Linear diagrams (chains of TransferFcn, StateSpace, Gain and Sum, a feedback loop, a discrete
// loop and a sampled one; tests/data/linearize/) through engine::linearize, then the LTI numerics
// (engine/infra/lti.h): A, B, C, D against the matrices written by hand from the blocks'
// realisations, and poles, zeros, DC gain and frequency response against the transfer
// function written by hand and against scipy.signal.
//
// Tolerances. A, B, C, D: 1e-12 relative to max(1, |entry|) -- a diagram of linear blocks
// whose Jacobians are declared is composed exactly, up to the rounding of a few products.
// Poles, zeros, DC gain, frequency response: 1e-10 relative (to max(1, |value|) for a pole or
// zero, which may be 0) -- eigenvalues and polynomial roots of these well-separated, low-order
// models are conditioned to lose at most a few digits of the matrices' 1e-16.
//
// The scipy values are printed by tests/engine/linearize_linear_reference.py (beside this
// file) and pasted below; the hand-written transfer functions are in each diagram's comment.

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/analysis/linearize.h"
#include "engine/infra/lti.h"
#include "engine/running/settings.h"
#include "tests/support/run_diagram.h"

namespace {

using cd = std::complex<double>;

constexpr double kMatrixTol = 1e-12;  // see the file comment
constexpr double kLtiTol = 1e-10;

// linearize_linear_reference.py's output: name -> values (row-major).
const std::map<std::string, std::vector<double>>& scipy_ref() {
  static const std::map<std::string, std::vector<double>> m = {
      {"w", {0.01, 0.3, 1.0, 2.0, 5.0, 20.0}},
      {"chain_num",
       {0.30000000000000004, 2.4999999999999973, 14.29999999999998, 32.499999999999964}},
      {"chain_den", {1.0, 5.0, 11.0, 15.0}},
      {"chain_zeros_re", {-3.527094805007263, -2.403119264163034, -2.403119264163034}},
      {"chain_zeros_im", {0.0, -4.993958902913656, 4.993958902913656}},
      {"chain_poles_re", {-1.000000000000001, -1.000000000000001, -2.9999999999999956}},
      {"chain_poles_im", {-2.0000000000000027, 2.0000000000000027, 0.0}},
      {"chain_dc", {2.1666666666666643}},
      {"chain_H_re",
       {2.166675614414577, 2.1743850263823674, 2.199999999999999, 1.150678733031677,
        0.054117647058823264, 0.2849045950646536}},
      {"chain_H_im",
       {-0.006355708584285408, -0.1948358894398277, -0.7999999999999996, -2.0180995475113104,
        -0.343529411764706, -0.05166637259597208}},
      {"feedback_num", {3.9999999999999964, 39.999999999999915}},
      {"feedback_den", {1.0, 11.000000000000002, 10.000000000000007, 40.00000000000003}},
      {"feedback_zeros_re", {-9.999999999999988}},
      {"feedback_zeros_im", {0.0}},
      {"feedback_poles_re", {-0.2957676380008913, -0.2957676380008913, -10.408464723998227}},
      {"feedback_poles_im", {-1.9379234894717259, 1.9379234894717259, 0.0}},
      {"feedback_dc", {0.9999999999999971}},
      {"feedback_H_re",
       {1.0000237505015677, 1.0217877699974345, 1.2971800433839433, -0.39999999999999175,
        -0.17912900575184834, -0.009998797739750718}},
      {"feedback_H_im",
       {-0.0015000756277399165, -0.04711035734945837, -0.26464208242949966, -3.1999999999999935,
        -0.027937551355793015, -0.0004608664288863142}},
      {"discrete_loop_num", {0.5000000000000004, 0.1999999999999995, -1.3877787807814457e-16}},
      {"discrete_loop_den", {1.0, -0.6000000000000001, 0.5999999999999999, 0.2}},
      {"discrete_loop_zeros_re", {6.938893903907233e-16, -0.39999999999999936}},
      {"discrete_loop_zeros_im", {0.0, 0.0}},
      {"discrete_loop_poles_re", {-0.2471161346825788, 0.4235580673412895, 0.4235580673412895}},
      {"discrete_loop_poles_im", {0.0, -0.7936842120264941, 0.7936842120264941}},
      {"discrete_loop_dc", {0.5833333333333334}},
      {"discrete_loop_H_re",
       {0.5833338333337152, 0.5837836429094354, 0.5883718053239682, 0.6039625714124811,
        0.7373479828359265, -0.3049689699184653}},
      {"discrete_loop_H_im",
       {-0.00016666690277804654, -0.005006381536696969, -0.01690549328835956, -0.035311915544310346,
        -0.12409123635865302, 0.017740852564918946}},
      {"sampled_plant_Ad", {0.9048374180359596}},
      {"sampled_plant_Bd", {0.09516258196404044}},
      {"sampled_loop_num", {0.19032516392808077}},
      {"sampled_loop_den", {1.0, -0.9048374180359596, 0.19032516392808088}},
      {"sampled_loop_zeros_re", {}},
      {"sampled_loop_zeros_im", {}},
      {"sampled_loop_poles_re", {0.3325958216324114, 0.5722415964035482}},
      {"sampled_loop_poles_im", {0.0, 0.0}},
      {"sampled_loop_dc", {0.6666666666666665}},
      {"sampled_loop_H_re",
       {0.6666604700826223, 0.6611092084517275, 0.6070354878032164, 0.452829158051643,
        -0.07093590732716869, -0.006599274635348844}},
      {"sampled_loop_H_im",
       {-0.0025573944298653063, -0.07638122859862595, -0.2435029292037809, -0.42272523494829795,
        -0.4558230475518492, 0.12012931618791177}},
  };
  return m;
}

const std::vector<double>& scipy_value(const std::string& name) {
  const auto it = scipy_ref().find(name);
  REQUIRE_MESSAGE(it != scipy_ref().end(), name);
  return it->second;
}

std::vector<cd> ref_complex(const std::string& name) {
  const auto& re = scipy_value(name + "_re");
  const auto& im = scipy_value(name + "_im");
  REQUIRE(re.size() == im.size());
  std::vector<cd> v;
  for (std::size_t k = 0; k < re.size(); ++k) v.emplace_back(re[k], im[k]);
  return v;
}

// Descending-power polynomial at z.
cd polyval(const std::vector<double>& p, cd z) {
  cd r = 0.0;
  for (double c : p) r = r * z + c;
  return r;
}

// A state of the hand-written model: its block and its element within the block.
struct HandState {
  std::string block;
  int element;
};

struct Hand {
  std::vector<HandState> states;
  Eigen::MatrixXd A, B, C, D;
  std::vector<double> num, den;  // the transfer function, descending powers
  std::vector<cd> poles, zeros;  // closed form where known (empty: from num, den only)
  double dc = 0.0;
};

engine::LinearModel linearize_file(const std::string& file, const std::string& input,
                                   const std::string& output) {
  const std::string path = tests::source_path("tests/data/linearize/" + file);
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), path);
  std::stringstream text;
  text << in.rdbuf();
  const auto cdg = tests::compile_text(text.str(), path);
  const engine::RunSettings s = engine::resolve_settings(cdg->source->settings, {}, cdg->file);
  engine::LinearizeRequest q;
  q.inputs = {input};
  q.outputs = {output};
  return engine::linearize(cdg, s, q);
}

// P with P(i, j) = 1 when the model's state i is the hand model's state j: the block is the
// name up to its first '.', the element counts the earlier states of the same block.
Eigen::MatrixXd permutation(const std::vector<std::string>& names, const Hand& h) {
  REQUIRE(names.size() == h.states.size());
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(names.size()),
                                            static_cast<Eigen::Index>(names.size()));
  std::map<std::string, int> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string block = names[i].substr(0, names[i].find('.'));
    const int element = seen[block]++;
    bool found = false;
    for (std::size_t j = 0; j < h.states.size(); ++j)
      if (h.states[j].block == block && h.states[j].element == element) {
        P(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = 1.0;
        found = true;
      }
    CAPTURE(names[i]);
    CHECK(found);
  }
  return P;
}

void check_matrix(const char* what, const Eigen::MatrixXd& got, const Eigen::MatrixXd& want) {
  CAPTURE(what);
  REQUIRE(got.rows() == want.rows());
  REQUIRE(got.cols() == want.cols());
  for (Eigen::Index r = 0; r < got.rows(); ++r)
    for (Eigen::Index c = 0; c < got.cols(); ++c) {
      CAPTURE(r);
      CAPTURE(c);
      CAPTURE(got(r, c));
      CAPTURE(want(r, c));
      CHECK(std::abs(got(r, c) - want(r, c)) <= kMatrixTol * std::max(1.0, std::abs(want(r, c))));
    }
}

// Every expected root has a computed one within tolerance (and the counts agree).
void check_roots(const char* what, const std::vector<cd>& got, const std::vector<cd>& want) {
  CAPTURE(what);
  REQUIRE(got.size() == want.size());
  std::vector<bool> used(got.size(), false);
  for (const cd& w : want) {
    CAPTURE(w);
    int best = -1;
    for (std::size_t k = 0; k < got.size(); ++k)
      if (!used[k] && (best < 0 || std::abs(got[k] - w) < std::abs(got[best] - w)))
        best = static_cast<int>(k);
    REQUIRE(best >= 0);
    used[best] = true;
    CAPTURE(got[best]);
    CHECK(std::abs(got[best] - w) <= kLtiTol * std::max(1.0, std::abs(w)));
  }
}

void check_value(const char* what, cd got, cd want) {
  CAPTURE(what);
  CAPTURE(got);
  CAPTURE(want);
  CHECK(std::abs(got - want) <= kLtiTol * std::abs(want));
}

// The LTI numbers of (A, B, C, D) at sample time h against the hand model and scipy's `name`.
void check_lti(const std::string& name, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
               const Eigen::MatrixXd& C, const Eigen::MatrixXd& D, double h, const Hand& hand) {
  // The hand-written transfer function against scipy's ss2tf of the hand-written matrices.
  const auto& num = scipy_value(name + "_num");
  const auto& den = scipy_value(name + "_den");
  REQUIRE(num.size() == hand.num.size());
  REQUIRE(den.size() == hand.den.size());
  for (std::size_t k = 0; k < num.size(); ++k) {
    CAPTURE(k);
    CHECK(std::abs(num[k] - hand.num[k]) <= kLtiTol * std::max(1.0, std::abs(hand.num[k])));
  }
  for (std::size_t k = 0; k < den.size(); ++k) {
    CAPTURE(k);
    CHECK(std::abs(den[k] - hand.den[k]) <= kLtiTol * std::max(1.0, std::abs(hand.den[k])));
  }

  std::vector<cd> poles;
  for (const auto& p : engine::lti::poles(A, h)) poles.push_back(p.value);
  check_roots("poles vs scipy", poles, ref_complex(name + "_poles"));
  if (!hand.poles.empty())
    check_roots("poles vs hand", poles, hand.poles);
  for (const cd& p : poles) {  // each pole is a root of the hand-written denominator
    CAPTURE(p);
    CHECK(std::abs(polyval(hand.den, p)) <= kLtiTol * std::max(1.0, std::pow(std::abs(p), 3)));
  }

  const std::vector<cd> zeros = engine::lti::zeros(A, B, C, D);
  check_roots("zeros vs scipy", zeros, ref_complex(name + "_zeros"));
  if (!hand.zeros.empty())
    check_roots("zeros vs hand", zeros, hand.zeros);

  const engine::lti::DcGain g = engine::lti::dcgain(A, B, C, D, h);
  CHECK_FALSE(g.singular);
  check_value("dc gain vs hand", g.gain(0, 0), hand.dc);
  check_value("dc gain vs scipy", g.gain(0, 0), scipy_value(name + "_dc")[0]);

  const std::vector<double>& w = scipy_value("w");
  const auto H = engine::lti::freqresp(A, B, C, D, w, h);
  const auto Href = ref_complex(name + "_H");
  REQUIRE(H.size() == w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    CAPTURE(w[k]);
    const cd s = h > 0 ? std::exp(cd(0.0, w[k] * h)) : cd(0.0, w[k]);
    check_value("H vs hand", H[k](0, 0), polyval(hand.num, s) / polyval(hand.den, s));
    check_value("H vs scipy", H[k](0, 0), Href[k]);
  }
}

void check_diagram(const std::string& file, const std::string& name, const std::string& input,
                   const std::string& output, double h, const Hand& hand) {
  CAPTURE(file);
  // The hand-written model itself against the transfer function and scipy (independent of
  // linearize: this checks the references).
  {
    INFO("hand-written matrices");
    check_lti(name, hand.A, hand.B, hand.C, hand.D, h, hand);
  }
  const engine::LinearModel lm = linearize_file(file, input, output);
  CHECK(lm.sample_time == h);
  const Eigen::MatrixXd A(lm.A), B(lm.B), C(lm.C), D(lm.D);
  const Eigen::MatrixXd P = permutation(lm.state_names, hand);
  check_matrix("A", A, P * hand.A * P.transpose());
  check_matrix("B", B, P * hand.B);
  check_matrix("C", C, hand.C * P.transpose());
  check_matrix("D", D, hand.D);
  INFO("linearized model");
  check_lti(name, A, B, C, D, h, hand);
}

Eigen::MatrixXd M(int r, int c, std::initializer_list<double> v) {
  Eigen::MatrixXd m(r, c);
  auto it = v.begin();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = *it++;
  return m;
}

}  // namespace

TEST_CASE("linearize linear: a chain of Gain, TransferFcn, StateSpace and Sum") {
  // tf = (s+4)/(s^2+2s+5): z' = [-2 -5; 1 0] z + [1; 0] (2u), tf.out = [1 4] z;
  // ss: w' = -3 w + tf.out, ss.out = 2 w + 0.5 tf.out; y = ss.out + 0.3 u.
  Hand h;
  h.states = {{"tf", 0}, {"tf", 1}, {"ss", 0}};
  h.A = M(3, 3, {-2, -5, 0, 1, 0, 0, 1, 4, -3});
  h.B = M(3, 1, {2, 0, 0});
  h.C = M(1, 3, {0.5, 2, 2});
  h.D = M(1, 1, {0.3});
  // (s+4)(s+7) / ((s^2+2s+5)(s+3)) + 0.3
  h.num = {0.3, 2.5, 14.3, 32.5};
  h.den = {1, 5, 11, 15};
  h.poles = {cd(-1, 2), cd(-1, -2), cd(-3, 0)};
  h.dc = 13.0 / 6.0;
  check_diagram("chain.xml", "chain", "u.out", "y.out", 0.0, h);
}

TEST_CASE("linearize linear: a feedback loop with a sensor in the feedback path") {
  // plant 1/(s^2 + s): p' = [-1 0; 1 0] p + [1; 0] v, y = [0 1] p; sensor q' = -10 q + 10 y;
  // v = 4 (r - q).
  Hand h;
  h.states = {{"plant", 0}, {"plant", 1}, {"sensor", 0}};
  h.A = M(3, 3, {-1, 0, -4, 1, 0, 0, 0, 10, -10});
  h.B = M(3, 1, {4, 0, 0});
  h.C = M(1, 3, {0, 1, 0});
  h.D = M(1, 1, {0});
  h.num = {4, 40};
  h.den = {1, 11, 10, 40};
  h.zeros = {cd(-10, 0)};
  h.dc = 1.0;
  check_diagram("feedback.xml", "feedback", "r.out", "plant.out", 0.0, h);
}

TEST_CASE("linearize linear: a discrete loop of DiscreteTransferFcn and UnitDelay") {
  // dtf (controllable canonical form): x+ = [0.6 -0.1; 1 0] x + [1; 0] e, y = [0.5 0.2] x;
  // d+ = y; e = r - d.
  Hand h;
  h.states = {{"dtf", 0}, {"dtf", 1}, {"d", 0}};
  h.A = M(3, 3, {0.6, -0.1, -1, 1, 0, 0, 0.5, 0.2, 0});
  h.B = M(3, 1, {1, 0, 0});
  h.C = M(1, 3, {0.5, 0.2, 0});
  h.D = M(1, 1, {0});
  h.num = {0.5, 0.2, 0};
  h.den = {1, -0.6, 0.6, 0.2};
  h.zeros = {cd(0, 0), cd(-0.4, 0)};
  h.dc = 7.0 / 12.0;
  check_diagram("discrete_loop.xml", "discrete_loop", "r.out", "dtf.out", 0.1, h);
}

TEST_CASE("linearize linear: a continuous plant under a sampled controller (zero-order hold)") {
  // plant 1/(s+1) held over T = 0.1: x+ = a x + b c, a = e^-T, b = 1 - a (cont2discrete);
  // c+ = 2 (r - x). T(z) = 2 b / (z^2 - a z + 2 b).
  const double a = std::exp(-0.1), b = -std::expm1(-0.1);
  CHECK(std::abs(a - scipy_value("sampled_plant_Ad")[0]) <= kLtiTol * a);
  CHECK(std::abs(b - scipy_value("sampled_plant_Bd")[0]) <= kLtiTol * b);
  Hand h;
  h.states = {{"plant", 0}, {"c", 0}};
  h.A = M(2, 2, {a, b, -2, 0});
  h.B = M(2, 1, {0, 2});
  h.C = M(1, 2, {1, 0});
  h.D = M(1, 1, {0});
  h.num = {2 * b};
  h.den = {1, -a, 2 * b};
  h.dc = 2.0 / 3.0;
  check_diagram("sampled_loop.xml", "sampled_loop", "r.out", "plant.out", 0.1, h);
}
