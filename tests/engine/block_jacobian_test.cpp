// The exact local Jacobians blocks declare (Block::output_jacobian, derivative_jacobian,
// discrete_jacobian; engine/model/jacobian.h) against central differences of the block's own
// calc functions, derivatives and discrete update, at random (seeded) inputs and states.
//
// Every entry of the numerical Jacobian is compared, so an entry the block writes wrongly and
// an entry it leaves out (taken as zero) both fail. The numerical derivative is Richardson's
// extrapolation of two central differences, (4 D(h/2) - D(h)) / 3 with h = 1e-3 max(1, |v|):
// its truncation error is O(h^4 f^(5)) ~ 1e-12 for these smooth pieces and its rounding
// error ~ 1e-16 |f| / h ~ 1e-13, so a tolerance of 1e-7 relative to max(1, |J|) leaves a
// margin of five orders of magnitude while a wrong sign, factor or index is off by O(1).
//
// Points are drawn where the blocks are smooth (|u| in [0.5, 1.5], breakpoints and
// thresholds outside that range); memory (regions, modes) is set by the case and held fixed, as
// the Jacobian describes the function calc computes in the block's current mode. The last
// test case builds every registered type from its datasheet example and checks that each one
// that declares a Jacobian there is covered here, so a type whose case is missing (or whose
// harness setup fails) is not silently skipped.

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/loading/datasheet.h"
#include "engine/model/jacobian.h"
#include "engine/model/registry.h"
#include "tests/support/block_harness.h"
#include "tests/support/make_block.h"
#include "tests/support/run_diagram.h"

namespace {

using engine::JacobianSink;
using tests::BlockHarness;

constexpr double kTol = 1e-7;  // relative to max(1, |J|): see the file comment

// The point: every input's value, the states and the memory.
struct Point {
  std::vector<Eigen::MatrixXd> inputs;  // per input, in declaration order
  Eigen::VectorXd x, xd, mem;
};

struct Case {
  std::string type;
  engine::Attributes::Raw attrs;
  std::vector<std::pair<std::string, int>> sizes;  // input name -> size (default 1)
  std::function<void(Point&)> setup = {};          // fixed inputs, memory, states
  bool example = false;  // build from the datasheet example instead of attrs
};

// Columns: the inputs' elements (in declaration order), then x, then xd.
struct Layout {
  std::vector<int> input_begin, input_size;
  int nx = 0, nxd = 0, nu = 0;
  int total() const { return nu + nx + nxd; }
};

double rnd(std::mt19937& g) {
  std::uniform_real_distribution<double> mag(0.5, 1.5);
  std::bernoulli_distribution sign(0.5);
  const double v = mag(g);
  return sign(g) ? v : -v;
}

// The element of the point that column `col` stands for.
double& element(Point& p, const Layout& L, int col) {
  if (col < L.nu) {
    std::size_t port = 0;
    while (port + 1 < L.input_begin.size() && col >= L.input_begin[port + 1]) ++port;
    return p.inputs[port].data()[col - L.input_begin[port]];
  }
  if (col < L.nu + L.nx)
    return p.x[col - L.nu];
  return p.xd[col - L.nu - L.nx];
}

// Dense matrix of what the block wrote (duplicates add), each index checked for range.
Eigen::MatrixXd dense(const JacobianSink& J, int rows, const Layout& L) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, L.total());
  for (const auto& e : J.entries()) {
    CAPTURE(e.row);
    CAPTURE(e.port);
    CAPTURE(e.index);
    REQUIRE(e.row >= 0);
    REQUIRE(e.row < rows);
    REQUIRE(e.index >= 0);
    int col = 0;
    switch (e.var) {
      case JacobianSink::Var::kInput:
        REQUIRE(e.port >= 0);
        REQUIRE(e.port < static_cast<int>(L.input_size.size()));
        REQUIRE(e.index < L.input_size[e.port]);
        col = L.input_begin[e.port] + e.index;
        break;
      case JacobianSink::Var::kState:
        REQUIRE(e.index < L.nx);
        col = L.nu + e.index;
        break;
      case JacobianSink::Var::kDiscreteState:
        REQUIRE(e.index < L.nxd);
        col = L.nu + L.nx + e.index;
        break;
    }
    M(e.row, col) += e.value;
  }
  return M;
}

struct Runner {
  BlockHarness& h;
  const engine::Block& b;
  Point p;
  Layout L;

  void apply(const Point& q) {
    for (std::size_t k = 0; k < b.inputs().size(); ++k) h.set(b.inputs()[k].name, q.inputs[k]);
    if (q.x.size())
      h.set_states(q.x);
    if (q.xd.size())
      h.set_discrete_states(q.xd);
    if (q.mem.size())
      h.set_memory(q.mem);
  }

  // Richardson-extrapolated central differences of f in every column, at p.
  Eigen::MatrixXd numeric(const std::function<Eigen::VectorXd()>& f, int rows) {
    Eigen::MatrixXd N(rows, L.total());
    for (int col = 0; col < L.total(); ++col) {
      const double h0 = 1e-3 * std::max(1.0, std::abs(element(p, L, col)));
      const auto f_at = [&](double d) {
        Point q = p;
        element(q, L, col) += d;
        apply(q);
        Eigen::VectorXd r = f();
        apply(p);
        return r;
      };
      const auto D = [&](double s) -> Eigen::VectorXd { return (f_at(s) - f_at(-s)) / (2 * s); };
      N.col(col) = (4.0 * D(h0 / 2) - D(h0)) / 3.0;
    }
    return N;
  }
};

void compare(const Eigen::MatrixXd& exact, const Eigen::MatrixXd& numeric) {
  REQUIRE(exact.rows() == numeric.rows());
  REQUIRE(exact.cols() == numeric.cols());
  for (Eigen::Index r = 0; r < exact.rows(); ++r)
    for (Eigen::Index c = 0; c < exact.cols(); ++c) {
      CAPTURE(r);
      CAPTURE(c);
      CAPTURE(exact(r, c));
      CAPTURE(numeric(r, c));
      CHECK(std::abs(exact(r, c) - numeric(r, c)) <= kTol * std::max(1.0, std::abs(exact(r, c))));
    }
}

// Runs one case at the point drawn from `seed`; true when every output (and ẋ, xd⁺ where the
// block has such states) declared a Jacobian and was compared.
bool run_case(const Case& c, unsigned seed) {
  std::unique_ptr<engine::Block> block = c.example
                                             ? engine::example_block(tests::registry(), c.type)
                                             : tests::make_block(c.type, c.attrs);
  BlockHarness h(*block);
  Runner R{h, *block, {}, {}};
  std::mt19937 g(seed);
  for (const auto& in : block->inputs()) {
    int n = 1;
    for (const auto& [name, size] : c.sizes)
      if (name == in.name)
        n = size;
    Eigen::MatrixXd v(n, 1);
    for (int k = 0; k < n; ++k) v(k, 0) = rnd(g);
    R.L.input_begin.push_back(R.L.nu);
    R.L.input_size.push_back(n);
    R.L.nu += n;
    R.p.inputs.push_back(v);
    h.set(in.name, v);
  }
  R.p.x = h.states();
  R.p.xd = h.discrete_states();
  for (Eigen::Index k = 0; k < R.p.x.size(); ++k) R.p.x[k] = rnd(g);
  for (Eigen::Index k = 0; k < R.p.xd.size(); ++k) R.p.xd[k] = rnd(g);
  R.p.mem = h.memory();
  if (c.setup)
    c.setup(R.p);
  R.L.nx = static_cast<int>(R.p.x.size());
  R.L.nxd = static_cast<int>(R.p.xd.size());
  R.apply(R.p);

  bool all = true;
  JacobianSink J;
  for (const auto& out : block->outputs()) {
    CAPTURE(out.name);
    R.apply(R.p);
    const int ny = static_cast<int>(h.eval(out.name).size());
    const bool declared = h.output_jacobian(out.name, J);
    CHECK(declared);
    all = all && declared;
    if (!declared)
      continue;
    const Eigen::MatrixXd exact = dense(J, ny, R.L);
    compare(exact, R.numeric([&] { return h.eval(out.name); }, ny));
  }
  if (R.L.nx > 0) {
    INFO("dx/dt");
    R.apply(R.p);
    const bool declared = h.derivative_jacobian(J);
    CHECK(declared);
    all = all && declared;
    if (declared)
      compare(dense(J, R.L.nx, R.L), R.numeric([&] { return h.derivatives(); }, R.L.nx));
  }
  if (R.L.nxd > 0) {
    INFO("xd+");
    R.apply(R.p);
    const bool declared = h.discrete_jacobian(J);
    CHECK(declared);
    all = all && declared;
    if (declared)
      compare(dense(J, R.L.nxd, R.L), R.numeric([&] { return h.update_discrete(); }, R.L.nxd));
  }
  return all;
}

// Memory (modes) of the point set to `v`.
std::function<void(Point&)> memory(std::vector<double> v) {
  return [v](Point& p) {
    REQUIRE(p.mem.size() == static_cast<Eigen::Index>(v.size()));
    for (std::size_t k = 0; k < v.size(); ++k) p.mem[static_cast<Eigen::Index>(k)] = v[k];
  };
}

std::vector<Case> cases() {
  using R = engine::Attributes::Raw;
  std::vector<Case> v;
  // math
  v.push_back({"Gain", R{{"k", "2.5"}}, {{"in", 3}}});
  v.push_back({"Gain", R{{"k", "[1 -2 3]"}}, {{"in", 3}}});
  v.push_back({"Gain", R{{"k", "[1 -2 3]"}}, {{"in", 1}}});
  v.push_back({"Gain", R{{"k", "[1 2 0; -3 4 5]"}}, {{"in", 3}}});
  v.push_back({"Sum", R{{"signs", "+-+"}}, {{"in1", 2}, {"in2", 1}, {"in3", 2}}});
  v.push_back({"Sum", R{{"signs", "-"}}, {{"in", 4}}});
  v.push_back({"Product", R{{"ops", "*/*"}}, {{"in1", 3}, {"in2", 3}, {"in3", 1}}});
  v.push_back({"Product", R{{"ops", "/"}}, {{"in", 3}}});
  v.push_back({"Product", R{{"ops", "*"}}, {{"in", 3}}});
  v.push_back({"Mux", R{{"inputs", "3"}}, {{"in1", 2}, {"in2", 1}, {"in3", 3}}});
  v.push_back({"Demux", R{{"widths", "[2 1 3]"}}, {{"in", 6}}});
  v.push_back({"Demux", R{{"outputs", "3"}}, {{"in", 6}}});
  v.push_back({"Selector", R{{"indices", "[3 1 3]"}}, {{"in", 4}}});
  v.push_back({"Abs", R{}, {{"in", 4}}});
  v.push_back({"Atan2", R{}, {{"in1", 3}, {"in2", 3}}});
  v.push_back({"Atan2", R{}, {{"in1", 3}, {"in2", 1}}});
  v.push_back(
      {"MinMax", R{{"function", "max"}, {"inputs", "3"}}, {{"in1", 3}, {"in2", 1}, {"in3", 3}}});
  v.push_back({"MinMax", R{{"function", "min"}}, {{"in", 4}}});
  v.push_back({"DotProduct", R{}, {{"in1", 3}, {"in2", 3}}});
  v.push_back({"CrossProduct", R{}, {{"in1", 3}, {"in2", 3}}});
  v.push_back({"CrossProduct", R{}, {{"in1", 2}, {"in2", 2}}});
  v.push_back({"Norm", R{}, {{"in", 3}}});
  v.push_back({"Unwrap", R{}, {{"in", 2}}});
  v.push_back({"Fcn",
               R{{"inputs", "2"},
                 {"expr", "sin(u1[1]) * u2 + u1[2]^2 / (1 + u2^2), exp(-u2) * atan(u1[1]) - t"}},
               {{"in1", 2}, {"in2", 1}}});
  v.push_back({"Fcn", R{{"expr", "sqrt(u^2 + 1) + cos(u) * tanh(u)"}}, {{"in", 1}}});
  // continuous
  v.push_back({"Integrator", R{{"x0", "[0 0 0]"}}, {{"in", 3}}});
  // Reset and initial-condition inputs act through major steps only: no entries.
  v.push_back({"Integrator",
               R{{"x0", "port"}, {"external_reset", "rising"}, {"reset_value", "port"}},
               {{"in", 2}, {"reset", 1}, {"reset_value", 2}, {"x0", 2}}});
  v.push_back({"Integrator",
               R{{"x0", "[0 0]"}, {"lower", "-5"}, {"upper", "5"}},
               {{"in", 2}},
               memory({1, 0})});  // element 1 held at the upper limit
  v.push_back(
      {"StateSpace",
       R{{"A", "[-1 2; -3 -4]"}, {"B", "[1 0; 0 2]"}, {"C", "[1 1; 0 3]"}, {"D", "[0.5 0; 0 0]"}},
       {{"in", 2}}});
  v.push_back({"TransferFcn", R{{"num", "[2 3 1]"}, {"den", "[1 4 5 2]"}}, {}});
  v.push_back({"TransferFcn", R{{"num", "[2 3 1]"}, {"den", "[2 3 5]"}}, {}});
  v.push_back({"TransferFcn", R{{"num", "[2]"}, {"den", "[4]"}}, {}});  // a pure gain
  v.push_back(
      {"ZeroPole", R{{"zeros", "[-1]"}, {"poles", "[-2 1; -2 -1; -3 0]"}, {"gain", "4"}}, {}});
  v.push_back({"ZeroPole", R{{"zeros", "[-1; -4]"}, {"poles", "[-2; -3]"}, {"gain", "4"}}, {}});
  // discrete
  v.push_back({"UnitDelay", R{{"x0", "[0 0]"}, {"period", "0.1"}}, {{"in", 2}}});
  v.push_back({"ZeroOrderHold", R{{"period", "0.1"}}, {{"in", 2}}});
  v.push_back({"Memory", R{{"initial", "[0 0]"}}, {{"in", 2}}});
  v.push_back({"DiscreteIntegrator", R{{"x0", "[0 0]"}, {"period", "0.1"}}, {{"in", 2}}});
  v.push_back({"DiscreteStateSpace",
               R{{"A", "[0.5 0.1; -0.2 0.8]"},
                 {"B", "[0 1; 1 0]"},
                 {"C", "[1 -1]"},
                 {"D", "[0 0.3]"},
                 {"period", "0.1"}},
               {{"in", 2}}});
  v.push_back(
      {"DiscreteTransferFcn",
       R{{"num", "[1 0.5 0.2]"}, {"den", "[2 -0.5 0.1]"}, {"x0", "[0 0 0 0]"}, {"period", "0.1"}},
       {{"in", 2}}});
  v.push_back(
      {"DiscreteTransferFcn", R{{"num", "[1]"}, {"den", "[1 -0.5]"}, {"period", "0.1"}}, {}});
  v.push_back({"DiscreteFilter",
               R{{"num", "[0.5 0.3 0.2 0.1]"}, {"den", "[2 -0.4 0.1]"}, {"period", "0.1"}},
               {{"in", 2}}});
  v.push_back(
      {"DiscreteFilter", R{{"num", "[0 0.5]"}, {"den", "[1 -0.4]"}, {"period", "0.1"}}, {}});
  // control
  v.push_back({"FirstOrder", R{{"tau", "0.3"}}, {}});
  v.push_back({"FirstOrder", R{{"tau", "0.3"}, {"period", "0.1"}, {"y0", "[0 0]"}}, {{"in", 2}}});
  v.push_back({"Pid",
               R{{"kp", "2"}, {"ki", "3"}, {"kd", "0.5"}, {"n", "20"}, {"x0", "[0 0]"}},
               {{"e", 2}}});
  v.push_back({"Pid",
               R{{"kp", "2"},
                 {"ki", "3"},
                 {"kd", "0.5"},
                 {"n", "20"},
                 {"lower", "-10"},
                 {"upper", "10"},
                 {"x0", "[0 0]"}},
               {{"e", 2}},
               memory({1, 0, 1, 0})});  // element 1 saturated and clamped
  v.push_back({"Pid",
               R{{"kp", "2"},
                 {"ki", "3"},
                 {"kd", "0.5"},
                 {"n", "10"},
                 {"period", "0.01"},
                 {"lower", "-10"},
                 {"upper", "10"},
                 {"x0", "[0 0]"}},
               {{"e", 2}}});
  v.push_back({"Pid",
               R{{"kp", "2"}, {"ki", "3"}, {"period", "0.01"}, {"lower", "-1"}, {"upper", "1"}},
               {{"e", 1}},
               [](Point& p) {
                 p.inputs[0](0, 0) = 1.0;  // v = 2 + I > 1: saturated, Ki e > 0: clamped
                 p.xd[0] = 0.5;
               }});
  v.push_back({"WrapAngle", R{}, {{"in", 3}}, [](Point& p) { p.inputs[0](1, 0) = 7.5; }});
  v.push_back({"BackwardDifference", R{{"period", "0.1"}}, {{"in", 2}}, [](Point& p) {
                 p.xd[2] = 1.0;
               }});  // primed
  v.push_back({"BackwardDifference", R{{"period", "0.1"}}, {{"in", 2}}, [](Point& p) {
                 p.xd[2] = 0.0;
               }});  // the first sample: y = 0
  // nonlinear
  v.push_back({"Saturation", R{{"lower", "-1"}, {"upper", "1"}}, {{"in", 3}}, memory({0, 1, -1})});
  v.push_back(
      {"Switch", R{{"threshold", "0"}}, {{"in1", 2}, {"in2", 2}, {"in3", 1}}, memory({1, 0})});
  v.push_back(
      {"Relay", R{{"on_threshold", "1"}, {"off_threshold", "-1"}}, {{"in", 2}}, memory({1, 0})});
  v.push_back(
      {"DeadZone", R{{"lower", "-0.2"}, {"upper", "0.3"}}, {{"in", 3}}, memory({0, 1, -1})});
  v.push_back({"CoulombViscousFriction",
               R{{"offset", "0.4"}, {"gain", "1.5"}},
               {{"in", 2}},
               memory({1, -1})});
  v.push_back({"Quantizer", R{{"interval", "0.5"}}, {{"in", 2}}});
  v.push_back({"Backlash", R{{"width", "0.4"}}, {{"in", 3}}, memory({1, 0, -1, 0.2, 0.3, -0.1})});
  v.push_back({"HitCrossing", R{{"level", "0.5"}}, {{"in", 2}}});
  v.push_back(
      {"MultiportSwitch", R{{"inputs", "3"}}, {{"in2", 2}, {"in3", 2}, {"in4", 2}}, memory({2})});
  // lookup
  v.push_back({"LookupTable1D",
               R{{"breakpoints", "[-2 -0.2 0.45 2]"}, {"table", "[1 3 -1 4]"}},
               {{"in", 4}},
               [](Point& p) { p.inputs[0](3, 0) = 2.5; }});  // one clipped
  v.push_back(
      {"LookupTable1D",
       R{{"breakpoints", "[-2 -0.2 0.45 2]"}, {"table", "[1 3 -1 4]"}, {"extrapolation", "linear"}},
       {{"in", 3}},
       [](Point& p) { p.inputs[0](2, 0) = -2.6; }});
  v.push_back({"LookupTable1D",
               R{{"breakpoints", "[-2 -0.2 0.45 2]"},
                 {"table", "[1 3 -1 4]"},
                 {"interpolation", "cubic"},
                 {"extrapolation", "linear"}},
               {{"in", 3}},
               [](Point& p) { p.inputs[0](2, 0) = 2.4; }});
  v.push_back({"LookupTable1D",
               R{{"breakpoints", "[-2 -0.2 0.45 2]"},
                 {"table", "[1 3 -1 4]"},
                 {"interpolation", "previous"}},
               {{"in", 3}}});
  v.push_back({"LookupTable2D",
               R{{"row_breakpoints", "[-2 -0.2 0.45 2]"},
                 {"column_breakpoints", "[-2 0.1 2]"},
                 {"table", "[1 2 0; 3 -1 4; 0 2 2; 5 1 -2]"}},
               {{"in1", 3}, {"in2", 3}},
               [](Point& p) { p.inputs[0](2, 0) = 2.3; }});  // one clipped
  v.push_back({"LookupTable2D",
               R{{"row_breakpoints", "[-2 -0.2 0.45 2]"},
                 {"column_breakpoints", "[-2 0.1 2]"},
                 {"table", "[1 2 0; 3 -1 4; 0 2 2; 5 1 -2]"},
                 {"extrapolation", "linear"}},
               {{"in1", 2}, {"in2", 1}},
               [](Point& p) { p.inputs[1](0, 0) = -2.4; }});
  // sources: functions of time alone
  for (const char* type : {"Constant", "Sine", "Step", "Ramp", "Clock", "Chirp", "PulseGenerator",
                           "SignalGenerator", "TimeSeries", "FromFile", "RepeatingSequence"})
    v.push_back({type, R{}, {}, {}, true});
  return v;
}

}  // namespace

TEST_CASE("block Jacobians: every declared entry against central differences of the block") {
  std::set<std::string> covered;
  unsigned seed = 1;
  for (const Case& c : cases()) {
    CAPTURE(c.type);
    std::string attrs;
    for (const auto& [k, val] : c.attrs) attrs += k + "=" + val + " ";
    CAPTURE(attrs);
    for (int rep = 0; rep < 3; ++rep, ++seed) {
      CAPTURE(seed);
      if (run_case(c, seed))
        covered.insert(c.type);
    }
  }
  // Every type whose Jacobian is declared in blocks/ (the list this test vouches for).
  const std::set<std::string> declared = {"Gain",
                                          "Sum",
                                          "Product",
                                          "Mux",
                                          "Demux",
                                          "Selector",
                                          "Abs",
                                          "Atan2",
                                          "MinMax",
                                          "DotProduct",
                                          "CrossProduct",
                                          "Norm",
                                          "Unwrap",
                                          "Fcn",
                                          "Integrator",
                                          "StateSpace",
                                          "TransferFcn",
                                          "ZeroPole",
                                          "UnitDelay",
                                          "ZeroOrderHold",
                                          "Memory",
                                          "DiscreteIntegrator",
                                          "DiscreteStateSpace",
                                          "DiscreteTransferFcn",
                                          "DiscreteFilter",
                                          "FirstOrder",
                                          "Pid",
                                          "WrapAngle",
                                          "BackwardDifference",
                                          "Saturation",
                                          "Switch",
                                          "Relay",
                                          "DeadZone",
                                          "CoulombViscousFriction",
                                          "Quantizer",
                                          "MultiportSwitch",
                                          "Backlash",
                                          "HitCrossing",
                                          "LookupTable1D",
                                          "LookupTable2D",
                                          "Constant",
                                          "Sine",
                                          "Step",
                                          "Ramp",
                                          "Clock",
                                          "Chirp",
                                          "PulseGenerator",
                                          "SignalGenerator",
                                          "TimeSeries",
                                          "FromFile",
                                          "RepeatingSequence"};
  for (const auto& t : declared) {
    CAPTURE(t);
    CHECK(covered.count(t) == 1);
  }
  CHECK(covered.size() >= declared.size());
}

TEST_CASE("block Jacobians: every registered type that declares one is covered above") {
  // Build every type from its datasheet example; one that declares a Jacobian there must be
  // in the generic test's list (a new declaration without a case fails here).
  std::set<std::string> listed;
  for (const Case& c : cases()) listed.insert(c.type);
  const engine::Registry& reg = tests::registry();
  int declaring = 0;
  for (const std::string& type : reg.types()) {
    CAPTURE(type);
    std::unique_ptr<engine::Block> block;
    try {
      block = engine::example_block(reg, type);
    } catch (const std::exception&) {
      continue;  // needs a file or a context the example cannot give
    }
    bool declares = false;
    try {
      BlockHarness h(*block);
      JacobianSink J;
      for (const auto& out : block->outputs())
        declares = declares || h.output_jacobian(out.name, J);
      declares = declares || h.derivative_jacobian(J) || h.discrete_jacobian(J);
    } catch (const std::exception&) {
      continue;  // the example does not lay out alone (sizes from a diagram)
    }
    if (!declares)
      continue;
    ++declaring;
    CHECK(listed.count(type) == 1);
  }
  CHECK(declaring >= 40);  // the discovery itself works (examples build and lay out)
}

TEST_CASE("block Jacobians: non-differentiable points are named with the side taken") {
  using R = engine::Attributes::Raw;
  const auto text = [](const std::string& type, const R& raw,
                       const std::vector<Eigen::MatrixXd>& in, const Eigen::VectorXd& mem = {},
                       const Eigen::VectorXd& x = {}) {
    auto block = tests::make_block(type, raw);
    BlockHarness h(*block);
    for (std::size_t k = 0; k < in.size(); ++k) h.set(block->inputs()[k].name, in[k]);
    if (x.size())
      h.set_states(x);
    if (mem.size())
      h.set_memory(mem);
    return h.nondifferentiable();
  };
  const auto m = [](double v) { return Eigen::MatrixXd::Constant(1, 1, v); };
  const auto v1 = [](double v) { return Eigen::VectorXd::Constant(1, v); };
  // Saturation at its upper limit, region memory linear / saturated.
  CHECK(text("Saturation", R{{"lower", "-1"}, {"upper", "2"}}, {m(2)}, v1(0)) ==
        "input at the upper limit 2: the linear side (slope 1) is taken");
  CHECK(text("Saturation", R{{"lower", "-1"}, {"upper", "2"}}, {m(2)}, v1(1)) ==
        "input at the upper limit 2: the saturated side (slope 0) is taken");
  CHECK(text("Saturation", R{{"lower", "-1"}, {"upper", "2"}}, {m(-1)}, v1(-1)) ==
        "input at the lower limit -1: the saturated side (slope 0) is taken");
  CHECK(text("Saturation", R{{"lower", "-1"}, {"upper", "2"}}, {m(0.5)}, v1(0)).empty());
  // Switch at its threshold.
  CHECK(text("Switch", R{{"threshold", "0.5"}}, {m(1), m(0.5), m(2)}, v1(1)) ==
        "control in2 at the threshold 0.5: in1 is passed (the side the switch holds)");
  CHECK(text("Switch", R{{"threshold", "0.5"}}, {m(1), m(0.7), m(2)}, v1(1)).empty());
  // Relay at a threshold: the state it keeps.
  CHECK(text("Relay", R{{"on_threshold", "1"}, {"off_threshold", "-1"}}, {m(-1)}, v1(1)) ==
        "input at the off threshold -1: the relay stays on (output 1, slope 0)");
  CHECK(text("Relay", R{{"on_threshold", "1"}, {"off_threshold", "-1"}}, {m(0.3)}, v1(1)).empty());
  // Abs and MinMax at a kink / tie.
  CHECK(text("Abs", R{}, {m(0)}) ==
        "input is 0, where |u| has a kink: the side u > 0 (slope 1) is taken");
  CHECK(text("MinMax", R{{"function", "max"}, {"inputs", "2"}}, {m(3), m(3)}) ==
        "inputs 'in1' and 'in2' tie for the max at element 1 (3): the slope of 'in1' is taken");
  // Integrator held at a limit.
  CHECK(text("Integrator", R{{"x0", "0"}, {"upper", "1"}}, {m(2)}, v1(1), v1(1)) ==
        "state at the upper limit 1: the held side (dx/dt = 0) is taken");
  // Fcn on a joint of a piecewise expression (found from its decisions), and off it.
  CHECK(text("Fcn", R{{"inputs", "2"}, {"expr", "abs(u1) + (u2 > 1 ? u2 : 2 * u2)"}},
             {m(0.5), m(1)}) ==
        "'abs(u1) + (u2 > 1 ? u2 : 2 * u2)' is at a joint of its pieces in u2 = 1: the "
        "derivatives of the branch the value takes are used");
  CHECK(
      text("Fcn", R{{"inputs", "2"}, {"expr", "abs(u1) + (u2 > 1 ? u2 : 2 * u2)"}}, {m(0), m(3)}) ==
      "'abs(u1) + (u2 > 1 ? u2 : 2 * u2)' is at a joint of its pieces in u1 = 0: the "
      "derivatives of the branch the value takes are used");
  CHECK(
      text("Fcn", R{{"inputs", "2"}, {"expr", "abs(u1) + (u2 > 1 ? u2 : 2 * u2)"}}, {m(0.5), m(3)})
          .empty());
  // A lookup table on an interior breakpoint (kink of the linear interpolation).
  CHECK(text("LookupTable1D", R{{"breakpoints", "[0 1 2]"}, {"table", "[0 2 3]"}}, {m(1)}) ==
        "input on breakpoint 2 (1), where the table has a kink: the slope of the segment above "
        "(1) is taken");
  CHECK(
      text("LookupTable1D", R{{"breakpoints", "[0 1 2]"}, {"table", "[0 2 3]"}}, {m(0.5)}).empty());
}
