// linearize(): A, B, C, D of continuous and discrete diagrams against matrices written by hand,
// analytic Jacobians, the dense route (global differences) and scipy's cont2discrete.
#include "engine/analysis/linearize.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/infra/lti.h"
#include "engine/model/diagram.h"
#include "engine/model/eval.h"
#include "engine/model/jacobian.h"
#include "engine/running/settings.h"
#include "engine/running/simulation.h"
#include "tests/support/run_diagram.h"

namespace {

struct Linearized {
  std::shared_ptr<const engine::CompiledDiagram> cd;
  engine::LinearModel lm;
};

Linearized lin(const std::string& xml, std::vector<std::string> inputs,
               std::vector<std::string> outputs, double at = 0.0, double sample_time = 0.0,
               engine::LinearizeRequest::Method method = engine::LinearizeRequest::Method::kCompose) {
  Linearized r;
  r.cd = tests::compile_text(xml);
  const engine::RunSettings s =
      engine::resolve_settings(r.cd->source->settings, {}, r.cd->file);
  engine::LinearizeRequest q;
  q.inputs = std::move(inputs);
  q.outputs = std::move(outputs);
  q.at = at;
  q.sample_time = sample_time;
  q.method = method;
  r.lm = engine::linearize(r.cd, s, q);
  return r;
}

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& m) { return Eigen::MatrixXd(m); }

double max_abs_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}
double max_abs_diff(const Eigen::SparseMatrix<double>& a, const Eigen::MatrixXd& b) {
  return max_abs_diff(dense(a), b);
}

// r -> e = r - 1.5 y -> TransferFcn (s+2)/(s+3) -> StateSpace -> y, fed back through a Gain.
// TransferFcn realises num/den in controllable canonical form: (s+2)/(s+3) = 1 - 1/(s+3),
// so z' = -3 z + e, tf.out = -z + e. The second input point adds w to tf.out.
const char* kLoop = R"(<diagram name="loop" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"  type="Constant" value="1"/>
  <block id="e"  type="Sum" signs="+-"/>
  <block id="tf" type="TransferFcn" num="[1 2]" den="[1 3]"/>
  <block id="ss" type="StateSpace" A="[0 1; -4 -0.5]" B="[0; 1]" C="[1 0]" D="0"/>
  <block id="k"  type="Gain" k="1.5"/>
  <connect from="r.out"  to="e.in1"/>
  <connect from="k.out"  to="e.in2"/>
  <connect from="e.out"  to="tf.in"/>
  <connect from="tf.out" to="ss.in"/>
  <connect from="ss.out" to="k.in"/>
  <log signal="ss.out" name="y"/>
</diagram>)";

// Central differences of a linear map have no truncation error: what remains is rounding,
// about eps |f| / h with h = cbrt(eps) (|f| ~ 10 here): 1e-9 bounds it with margin.
constexpr double kLinearTol = 1e-9;

}  // namespace

TEST_CASE("linearize: a feedback loop of TransferFcn, StateSpace, Gain and Sum") {
  const Linearized r = lin(kLoop, {"r.out", "tf.out"}, {"ss.out", "e.out", "tf.out"});
  const engine::LinearModel& m = r.lm;
  REQUIRE(m.state_names.size() == 3);
  // states: z (tf), x1, x2 (ss)
  CHECK(m.state_names[0].rfind("tf.", 0) == 0);
  CHECK(m.state_names[1].rfind("ss.", 0) == 0);
  Eigen::MatrixXd A(3, 3), B(3, 2), C(3, 3), D(3, 2);
  A << -3, -1.5, 0,  //  z'  = -3 z + r - 1.5 x1
      0, 0, 1,       //  x1' = x2
      -1, -5.5, -0.5;  // x2' = -4 x1 - 0.5 x2 + (-z + r - 1.5 x1 + w)
  B << 1, 0, 0, 0, 1, 1;
  C << 0, 1, 0,   // ss.out = x1
      0, -1.5, 0,  // e.out = r - 1.5 x1
      -1, -1.5, 0;  // tf.out = -z + e + w
  D << 0, 0, 1, 0, 1, 1;
  CHECK(max_abs_diff(m.A, A) < kLinearTol);
  CHECK(max_abs_diff(m.B, B) < kLinearTol);
  CHECK(max_abs_diff(m.C, C) < kLinearTol);
  CHECK(max_abs_diff(m.D, D) < kLinearTol);
  CHECK(m.error_estimate < kLinearTol);
  CHECK(m.input_names == std::vector<std::string>{"r.out", "tf.out"});
  CHECK(m.output_names == std::vector<std::string>{"ss.out", "e.out", "tf.out"});
  CHECK(m.t == 0.0);
  CHECK(m.sample_time == 0.0);
  CHECK(m.warnings.empty());
}

TEST_CASE("Simulation::derivatives_with_offsets: an offset on a constant output lasts one evaluation") {
  // r.out is computed once (a constant): its offset is added for the evaluation and its value
  // restored after it, so the next evaluation without offsets sees r again.
  const auto cd = tests::compile_text(kLoop);
  engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, cd->file));
  const auto [rb, ro] = cd->find_output("r.out");
  const std::vector<double> x{0.1, 0.2, 0.3};
  std::vector<double> plain(3), perturbed(3), after(3);
  sim.derivatives(0.0, x, plain);
  const double du = 0.5;
  const std::vector<engine::Simulation::SignalOffset> off{{rb, ro, std::span<const double>(&du, 1)}};
  sim.derivatives_with_offsets(0.0, x, off, perturbed);
  CHECK(perturbed[0] == doctest::Approx(plain[0] + 0.5).epsilon(1e-14));  // z' = -3 z + e
  CHECK(perturbed[2] == doctest::Approx(plain[2] + 0.5).epsilon(1e-14));
  sim.derivatives(0.0, x, after);
  CHECK(after == plain);
  sim.derivatives_with_offsets(0.0, x, {}, after);
  CHECK(after == plain);
}

namespace {
// Van der Pol, x1' = x2, x2' = mu (1 - x1^2) x2 - x1, started at (a, b).
std::string van_der_pol(double a, double b) {
  return R"(<diagram name="vdp" t_end="2" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.1">
  <param name="mu" value="1.5"/>
  <block id="x1" type="Integrator" x0=")" + std::to_string(a) + R"("/>
  <block id="x2" type="Integrator" x0=")" + std::to_string(b) + R"("/>
  <block id="f"  type="Fcn" inputs="2" expr="mu*(1-u1^2)*u2-u1"/>
  <connect from="x2.out" to="x1.in"/>
  <connect from="x1.out" to="f.in1"/>
  <connect from="x2.out" to="f.in2"/>
  <connect from="f.out"  to="x2.in"/>
</diagram>)";
}

Eigen::Matrix2d vdp_jacobian(double mu, double x1, double x2) {
  Eigen::Matrix2d J;
  J << 0, 1, -2 * mu * x1 * x2 - 1, mu * (1 - x1 * x1);
  return J;
}
}  // namespace

TEST_CASE("linearize: Van der Pol against its analytic Jacobian at several points") {
  // f is a cubic: the Richardson combination of two central differences is exact for it, so
  // only rounding remains (eps |f| / h ~ 1e-10 at these points); 1e-8 bounds it.
  const double mu = 1.5;
  for (const auto& [a, b] : {std::pair{2.0, 0.0}, {0.5, -1.0}, {-1.25, 2.5}, {3.0, 4.0}}) {
    CAPTURE(a);
    CAPTURE(b);
    const Linearized r = lin(van_der_pol(a, b), {}, {"x1.out"});
    CHECK(max_abs_diff(r.lm.A, vdp_jacobian(mu, a, b)) < 1e-8);
    CHECK(max_abs_diff(r.lm.C, Eigen::RowVector2d(1, 0)) < 1e-8);
    CHECK(r.lm.error_estimate < 1e-6);
  }
}

TEST_CASE("linearize: the operating point at t > 0 is the simulated state there") {
  const Linearized r = lin(van_der_pol(2.0, 0.0), {"f.out"}, {"x2.out"}, 1.0);
  CHECK(r.lm.t == 1.0);
  REQUIRE(r.lm.x.size() == 2);
  // not the initial state: the oscillator has moved
  CHECK(std::abs(r.lm.x[0] - 2.0) > 0.1);
  CHECK(max_abs_diff(r.lm.A, vdp_jacobian(1.5, r.lm.x[0], r.lm.x[1])) < 1e-8);
  Eigen::Vector2d B(0, 1);  // f.out's perturbation enters x2' only
  CHECK(max_abs_diff(r.lm.B, B) < 1e-8);
}

TEST_CASE("linearize: an input that reaches no state and no output gives zero columns and a warning") {
  const std::string xml = R"(<diagram name="dead" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="c"  type="Constant" value="2"/>
  <block id="g"  type="Gain" k="3"/>
  <block id="x"  type="Integrator" x0="1"/>
  <block id="n"  type="Gain" k="-1"/>
  <connect from="c.out" to="g.in"/>
  <connect from="n.out" to="x.in"/>
  <connect from="x.out" to="n.in"/>
</diagram>)";
  const Linearized r = lin(xml, {"g.out", "x.out"}, {"x.out"});
  REQUIRE(r.lm.B.cols() == 2);
  CHECK(dense(r.lm.B).col(0).isZero(0.0));
  CHECK(dense(r.lm.D).col(0).isZero(0.0));
  CHECK(std::abs(r.lm.B.coeff(0, 1) + 1.0) < kLinearTol);  // x' = -(x + w)
  CHECK(std::abs(r.lm.D.coeff(0, 1) - 1.0) < kLinearTol);
  REQUIRE(r.lm.warnings.size() == 1);
  CHECK(r.lm.warnings[0].find("input 'g.out' reaches no state and no output") != std::string::npos);
}

TEST_CASE("linearize: a bad address, a time outside the run and a sample time a block does not run at are refused") {
  const auto message = [](const std::string& xml, std::vector<std::string> in,
                          std::vector<std::string> out, double at = 0.0,
                          double h = 0.0) -> std::string {
    try {
      lin(xml, std::move(in), std::move(out), at, h);
    } catch (const engine::DiagramError& e) {
      return e.what();
    }
    return "no error";
  };
  std::string m = message(kLoop, {"nosuch.out"}, {"ss.out"});
  CHECK(m.find("test.xml") != std::string::npos);
  CHECK(m.find("--input 'nosuch.out': no such signal") != std::string::npos);
  m = message(kLoop, {"r.out"}, {"ss.y"});
  CHECK(m.find("--output 'ss.y': no such signal") != std::string::npos);
  m = message(kLoop, {"r.out"}, {"ss.out"}, 5.0);
  CHECK(m.find("--at 5: the operating point time must lie in [0, 1]") != std::string::npos);
  m = message(R"(<diagram name="d" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="c" type="Constant" value="1"/>
  <block id="d" type="UnitDelay" period="0.1" x0="0"/>
  <connect from="c.out" to="d.in"/>
</diagram>)",
              {"c.out"}, {"d.out"}, 0.0, 0.3);
  CHECK(m.find("--sample-time 0.3: block 'd' (UnitDelay) runs every 0.1 s") != std::string::npos);
}

TEST_CASE("linearize: a vector signal gives one input or output per element, named addr[k]") {
  const std::string xml = R"(<diagram name="vec" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="u"  type="Constant" value="1"/>
  <block id="ss" type="StateSpace" A="[-1 0; 0 -2]" B="[1; 3]" C="[1 0; 0 1]" D="[0; 0]"/>
  <connect from="u.out" to="ss.in"/>
</diagram>)";
  // The perturbation of ss.out is added to the signal that is read: D's block for it is I.
  const Linearized r = lin(xml, {"u.out", "ss.out"}, {"ss.out"});
  CHECK(r.lm.input_names == std::vector<std::string>{"u.out", "ss.out[1]", "ss.out[2]"});
  CHECK(r.lm.output_names == std::vector<std::string>{"ss.out[1]", "ss.out[2]"});
  Eigen::MatrixXd A(2, 2), B(2, 3), C(2, 2), D(2, 3);
  A << -1, 0, 0, -2;
  B << 1, 0, 0, 3, 0, 0;
  C << 1, 0, 0, 1;
  D << 0, 1, 0, 0, 0, 1;
  CHECK(max_abs_diff(r.lm.A, A) < kLinearTol);
  CHECK(max_abs_diff(r.lm.B, B) < kLinearTol);
  CHECK(max_abs_diff(r.lm.C, C) < kLinearTol);
  CHECK(max_abs_diff(r.lm.D, D) < kLinearTol);
}

TEST_CASE("linear_model_json: the keys of the record, numbers that read back, [] for no rows") {
  engine::LinearModel m;
  Eigen::MatrixXd A(1, 1);
  A << 0.1;
  m.A = A.sparseView();
  m.B.resize(1, 0);
  m.C.resize(0, 1);
  m.D.resize(0, 0);
  m.state_names = {"x.x"};
  m.t = 2.5;
  m.error_estimate = 1e-12;
  const std::string j = engine::linear_model_json(m);
  CHECK(j ==
        "{\n  \"A\": [\n    [0.1]\n  ],\n  \"B\": [\n    []\n  ],\n  \"C\": [],\n  \"D\": [],\n"
        "  \"states\": [\"x.x\"],\n  \"inputs\": [],\n  \"outputs\": [],\n  \"t\": 2.5,\n"
        "  \"sample_time\": 0,\n  \"error_estimate\": 1e-12\n}\n");
}

TEST_CASE("Simulation::derivatives_with_offsets: zero offsets give derivatives() to the last bit") {
  // The offset path calls each output's calc function; runs go through the execution plan's
  // kernels. Both must be the same model: equal bits, not a tolerance.
  for (const std::string& xml : {std::string(kLoop), van_der_pol(0.7, -0.3)}) {
    const auto cd = tests::compile_text(xml);
    engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, cd->file));
    const int n = cd->tables.num_x;
    std::vector<double> x(static_cast<std::size_t>(n)), plain(x.size()), zero(x.size());
    for (int i = 0; i < n; ++i) x[i] = 0.3 * (i + 1) - 0.45;
    sim.derivatives(0.25, x, plain);
    std::vector<engine::Simulation::SignalOffset> offs;
    std::vector<double> zeros(8, 0.0);
    for (int b = 0; b < cd->num_blocks(); ++b) {
      if (cd->tables.blocks[b].block->outputs().empty()) continue;
      const int k = cd->tables.blocks[b].output_begin;
      const int size = cd->tables.output_shape[k].size();
      offs.push_back({b, 0, std::span<const double>(zeros.data(), static_cast<std::size_t>(size))});
    }
    REQUIRE_FALSE(offs.empty());
    sim.derivatives_with_offsets(0.25, x, offs, zero);
    CHECK(zero == plain);
  }
}

// ---- composition of local Jacobians ---------------------------------------------------------

namespace {

using Method = engine::LinearizeRequest::Method;

// The composed model against the dense route (global central differences, the previous
// implementation) on the same diagram and point. Both are differences of the same functions:
// for linear blocks both are exact up to rounding (~1e-10, see kLinearTol); for the nonlinear
// ones each is within its own error estimate (plus rounding), so the sum of both bounds them.
void check_against_dense(const std::string& xml, const std::vector<std::string>& in,
                         const std::vector<std::string>& out, double at = 0.0) {
  const Linearized c = lin(xml, in, out, at, 0.0, Method::kCompose);
  const Linearized d = lin(xml, in, out, at, 0.0, Method::kDense);
  const double tol = 10 * (c.lm.error_estimate + d.lm.error_estimate) + kLinearTol;
  CHECK(max_abs_diff(c.lm.A, dense(d.lm.A)) < tol);
  CHECK(max_abs_diff(c.lm.B, dense(d.lm.B)) < tol);
  CHECK(max_abs_diff(c.lm.C, dense(d.lm.C)) < tol);
  CHECK(max_abs_diff(c.lm.D, dense(d.lm.D)) < tol);
  CHECK(c.lm.state_names == d.lm.state_names);
  CHECK(c.lm.x == d.lm.x);
}

// A pendulum with damping c and a torque input tau:
//   th' = om,  om' = -(g/l) sin th - c om + tau / (m l^2)
std::string pendulum(double th0, double om0) {
  return R"xml(<diagram name="pend" t_end="2" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.1">
  <param name="g" value="9.81"/>
  <param name="l" value="0.7"/>
  <param name="m" value="1.3"/>
  <param name="c" value="0.4"/>
  <block id="tau" type="Constant" value="0.2"/>
  <block id="th"  type="Integrator" x0=")xml" + std::to_string(th0) + R"xml("/>
  <block id="om"  type="Integrator" x0=")xml" + std::to_string(om0) + R"xml("/>
  <block id="f"   type="Fcn" inputs="3" expr="-g/l*sin(u1) - c*u2 + u3/(m*l^2)"/>
  <block id="s"   type="Fcn" inputs="1" expr="l*sin(u1)"/>
  <connect from="om.out"  to="th.in"/>
  <connect from="th.out"  to="f.in1"/>
  <connect from="om.out"  to="f.in2"/>
  <connect from="tau.out" to="f.in3"/>
  <connect from="f.out"   to="om.in"/>
  <connect from="th.out"  to="s.in"/>
</diagram>)xml";
}

}  // namespace

TEST_CASE("linearize: composition equals the global differences (loop, Van der Pol, pendulum)") {
  check_against_dense(kLoop, {"r.out", "tf.out"}, {"ss.out", "e.out", "tf.out"});
  check_against_dense(van_der_pol(0.5, -1.0), {"f.out"}, {"x1.out", "f.out"});
  check_against_dense(van_der_pol(2.0, 0.0), {"f.out"}, {"x2.out"}, 1.0);
  check_against_dense(pendulum(0.3, -0.2), {"tau.out"}, {"s.out", "f.out"}, 0.5);
}

TEST_CASE("linearize: a pendulum against its analytic Jacobian at several points") {
  const double g = 9.81, l = 0.7, m = 1.3, c = 0.4;
  for (const auto& [th, om] : {std::pair{0.0, 0.0}, {0.3, -0.2}, {2.0, 1.0}, {3.14159, 0.5}, {-1.2, 3.0}}) {
    CAPTURE(th);
    CAPTURE(om);
    const Linearized r = lin(pendulum(th, om), {"tau.out"}, {"s.out"});
    Eigen::Matrix2d A;
    A << 0, 1, -g / l * std::cos(th), -c;
    const Eigen::Vector2d B(0, 1 / (m * l * l));
    const Eigen::RowVector2d C(l * std::cos(th), 0);
    // error_estimate bounds the error of D(h/2); the Richardson value is within a few times
    // it (rounding included): 10 x it, plus 1e-12 for the declared (exact) case.
    const double tol = 10 * r.lm.error_estimate + 1e-12;
    CHECK(max_abs_diff(r.lm.A, A) <= tol);
    CHECK(max_abs_diff(r.lm.B, B) <= tol);
    CHECK(max_abs_diff(r.lm.C, C) <= tol);
    CHECK(max_abs_diff(r.lm.D, Eigen::MatrixXd::Zero(1, 1)) <= tol);
    CHECK(r.lm.error_estimate < 1e-6);
  }
}

TEST_CASE("linearize: a subsystem and an enabled subsystem that does not run at the point") {
  // The loop with its Gain inside an inline subsystem (qualified ids, ports through it).
  const std::string sub = R"(<diagram name="sub" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"  type="Constant" value="1"/>
  <block id="e"  type="Sum" signs="+-"/>
  <block id="tf" type="TransferFcn" num="[1 2]" den="[1 3]"/>
  <subsystem id="p">
    <inport name="u"/>
    <block id="ss" type="StateSpace" A="[0 1; -4 -0.5]" B="[0; 1]" C="[1 0]" D="0"/>
    <block id="k"  type="Gain" k="1.5"/>
    <connect from="u" to="ss.in"/>
    <connect from="ss.out" to="k.in"/>
    <outport name="y" from="k.out"/>
  </subsystem>
  <connect from="r.out"  to="e.in1"/>
  <connect from="p.y"    to="e.in2"/>
  <connect from="e.out"  to="tf.in"/>
  <connect from="tf.out" to="p.u"/>
</diagram>)";
  check_against_dense(sub, {"r.out"}, {"p.ss.out", "e.out"});
  const Linearized s = lin(sub, {"r.out"}, {"p.ss.out"});
  Eigen::MatrixXd A(3, 3);
  A << -3, -1.5, 0, 0, 0, 1, -1, -5.5, -0.5;  // as kLoop's
  CHECK(max_abs_diff(s.lm.A, A) < kLinearTol);

  // Enabled while e.out > 0; at t = 0 the enable signal is -1: the subsystem does not run,
  // its integrator is held (x' = 0) and its output keeps its value (a zero row). (An
  // outport of a subsystem is not a signal address here: its integrator's output is read.)
  const std::string en = R"(<diagram name="en" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="e"   type="Constant" value="-1"/>
  <block id="u"   type="Constant" value="2"/>
  <block id="x"   type="Integrator" x0="0.5"/>
  <block id="n"   type="Gain" k="-2"/>
  <subsystem id="sub" enable="e.out">
    <inport name="u"/>
    <block id="int" type="Integrator"/>
    <block id="g" type="Gain" k="3"/>
    <connect from="u" to="g.in"/>
    <connect from="g.out" to="int.in"/>
    <outport name="y" from="int.out" initial="0"/>
  </subsystem>
  <connect from="u.out" to="sub.u"/>
  <connect from="x.out" to="n.in"/>
  <connect from="n.out" to="x.in"/>
</diagram>)";
  check_against_dense(en, {"u.out"}, {"sub.int.out", "x.out"});
  const Linearized r = lin(en, {"u.out"}, {"sub.int.out", "x.out"});
  REQUIRE(r.lm.A.rows() == 2);
  Eigen::MatrixXd Ae = Eigen::MatrixXd::Zero(2, 2);
  Ae(0, 0) = -2;  // x' = -2 x; the disabled integrator: 0
  CHECK(max_abs_diff(r.lm.A, Ae) < kLinearTol);
  CHECK(dense(r.lm.B).isZero(0.0));  // u reaches only the disabled subsystem
  CHECK(std::abs(r.lm.C.coeff(1, 0) - 1.0) < kLinearTol);
  CHECK(dense(r.lm.C).row(0).isZero(0.0));
}

namespace {

// Test blocks that declare their Jacobians (built into a diagram directly, not registered).
class DeclaredSine final : public engine::Block {  // y = sin(u), dy/du = cos(u) declared
 public:
  explicit DeclaredSine(std::string id) : Block(std::move(id), "DeclaredSine") {
    in_ = declare_input("in", engine::Shape::scalar());
    declare_output("out", engine::Shape::scalar(), &DeclaredSine::calc_y, {in_});
  }
  bool output_jacobian(engine::OutputPort, const engine::Eval& ev,
                       engine::JacobianSink& J) const override {
    J.input(0, in_, 0, std::cos(ev.input(in_)[0]));
    return true;
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y[0] = std::sin(ev.input(in_)[0]); }
  engine::InputPort in_;
};

class DeclaredIntegrator final : public engine::Block {  // x' = k u, y = x, both declared
 public:
  DeclaredIntegrator(std::string id, double x0, double k)
      : Block(std::move(id), "DeclaredIntegrator"), k_(k) {
    in_ = declare_input("in", engine::Shape::scalar());
    declare_output("out", engine::Shape::scalar(), &DeclaredIntegrator::calc_y, engine::kNoFeedthrough);
    declare_state("x", Eigen::VectorXd::Constant(1, x0));
  }
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override {
    xdot[0] = k_ * ev.input(in_)[0];
  }
  bool output_jacobian(engine::OutputPort, const engine::Eval&, engine::JacobianSink& J) const override {
    J.state(0, 0, 1.0);
    return true;
  }
  bool derivative_jacobian(const engine::Eval&, engine::JacobianSink& J) const override {
    J.input(0, in_, 0, k_);
    return true;
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y[0] = ev.states()[0]; }
  double k_;
  engine::InputPort in_;
};

// y = |u|; at u = 0 it declares the right side's slope and says so.
class Kink final : public engine::Block {
 public:
  explicit Kink(std::string id) : Block(std::move(id), "Kink") {
    in_ = declare_input("in", engine::Shape::scalar());
    declare_output("out", engine::Shape::scalar(), &Kink::calc_y, {in_});
  }
  bool output_jacobian(engine::OutputPort, const engine::Eval& ev, engine::JacobianSink& J) const override {
    J.input(0, in_, 0, ev.input(in_)[0] >= 0 ? 1.0 : -1.0);
    return true;
  }
  std::string nondifferentiable(const engine::Eval& ev) const override {
    return ev.input(in_)[0] == 0.0 ? "input at the kink 0: the right side (slope 1) is taken" : "";
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y[0] = std::abs(ev.input(in_)[0]); }
  engine::InputPort in_;
};

// x1 -> sin -> x2' = -2 sin(x1), x1' = 3 x2 (all declared), and a Kink reading x2.
engine::LinearModel declared_model(double x1, double x2) {
  auto d = std::make_shared<engine::Diagram>("declared");
  d->settings.solver = "cvode-bdf";
  d->settings.rtol = 1e-8;
  d->settings.atol = 1e-10;
  d->settings.t_end = 1.0;
  d->settings.output_step = 0.1;
  d->add(std::make_unique<DeclaredIntegrator>("x1", x1, 3.0));
  d->add(std::make_unique<DeclaredIntegrator>("x2", x2, -2.0));
  d->add(std::make_unique<DeclaredSine>("s"));
  d->add(std::make_unique<Kink>("k"));
  d->connect("x2.out", "x1.in");
  d->connect("x1.out", "s.in");
  d->connect("s.out", "x2.in");
  d->connect("x2.out", "k.in");
  const auto cd = engine::compile(d);
  engine::LinearizeRequest q;
  q.inputs = {"s.out"};
  q.outputs = {"k.out", "s.out"};
  return engine::linearize(cd, engine::resolve_settings(cd->source->settings, {}, "declared"), q);
}

}  // namespace

TEST_CASE("linearize: blocks that declare their Jacobians are composed exactly, error_estimate 0") {
  const engine::LinearModel m = declared_model(0.4, -0.3);
  CHECK(m.error_estimate == 0.0);
  // exact: the declared values, no differences (a numeric cos(0.4) would miss by ~1e-10)
  CHECK(m.A.coeff(0, 1) == 3.0);
  CHECK(m.A.coeff(1, 0) == -2.0 * std::cos(0.4));
  CHECK(m.A.coeff(0, 0) == 0.0);
  CHECK(m.A.coeff(1, 1) == 0.0);
  CHECK(m.A.nonZeros() == 2);  // sparse: the zeros are not stored
  CHECK(m.B.coeff(1, 0) == -2.0);
  CHECK(m.C.coeff(0, 1) == -1.0);  // k = |x2|, x2 < 0
  CHECK(m.C.coeff(1, 0) == std::cos(0.4));
  CHECK(m.D.coeff(1, 0) == 1.0);
  CHECK(m.warnings.empty());
}

TEST_CASE("linearize: a block that is not differentiable at the point is named in a warning") {
  const engine::LinearModel m = declared_model(0.4, 0.0);
  REQUIRE(m.warnings.size() == 1);
  CHECK(m.warnings[0] ==
        "block 'k' (Kink) is not differentiable at the operating point: input at the kink 0: "
        "the right side (slope 1) is taken");
  CHECK(m.C.coeff(0, 1) == 1.0);
}

// ---- discrete models --------------------------------------------------------------------------

TEST_CASE("linearize: a UnitDelay loop gives the discrete model at its period") {
  // xd+ = r - 0.5 xd, y = xd: A = -0.5, B = 1, C = 1, D = 0 (linear: to rounding).
  const std::string xml = R"(<diagram name="ud" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r" type="Constant" value="1"/>
  <block id="e" type="Sum" signs="+-"/>
  <block id="k" type="Gain" k="0.5"/>
  <block id="d" type="UnitDelay" period="0.1" x0="0"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="k.out" to="e.in2"/>
  <connect from="e.out" to="d.in"/>
  <connect from="d.out" to="k.in"/>
</diagram>)";
  for (const double h : {0.0, 0.1}) {
    const Linearized r = lin(xml, {"r.out"}, {"d.out", "e.out"}, 0.0, h);
    CHECK(r.lm.sample_time == 0.1);
    CHECK(r.lm.state_names == std::vector<std::string>{"d.x"});
    CHECK(max_abs_diff(r.lm.A, Eigen::MatrixXd::Constant(1, 1, -0.5)) < kLinearTol);
    CHECK(max_abs_diff(r.lm.B, Eigen::MatrixXd::Constant(1, 1, 1.0)) < kLinearTol);
    Eigen::MatrixXd C(2, 1), D(2, 1);
    C << 1, -0.5;
    D << 0, 1;
    CHECK(max_abs_diff(r.lm.C, C) < kLinearTol);
    CHECK(max_abs_diff(r.lm.D, D) < kLinearTol);
  }
}

TEST_CASE("linearize: a DiscreteStateSpace gives its own matrices") {
  const std::string xml = R"(<diagram name="dss" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.05">
  <block id="u" type="Constant" value="0.3"/>
  <block id="p" type="DiscreteStateSpace" A="[0.5 0.1; -0.2 0.8]" B="[0; 1]" C="[1 2]" D="0.25" period="0.05"/>
  <connect from="u.out" to="p.in"/>
</diagram>)";
  const Linearized r = lin(xml, {"u.out"}, {"p.out"});
  CHECK(r.lm.sample_time == 0.05);
  CHECK(r.lm.state_names == std::vector<std::string>{"p.x[1]", "p.x[2]"});
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2), D(1, 1);
  A << 0.5, 0.1, -0.2, 0.8;
  B << 0, 1;
  C << 1, 2;
  D << 0.25;
  CHECK(max_abs_diff(r.lm.A, A) < kLinearTol);
  CHECK(max_abs_diff(r.lm.B, B) < kLinearTol);
  CHECK(max_abs_diff(r.lm.C, C) < kLinearTol);
  CHECK(max_abs_diff(r.lm.D, D) < kLinearTol);
}

TEST_CASE("linearize: a continuous plant, a zero-order hold and a discrete PI controller") {
  // plant 2/(s+3): z' = -3 z + v, y = 2 z; e = r - y sampled every H; PI controller
  // xc+ = xc + H e, v = Ki xc + Kp e (held). Over one period, with Phi = exp(-3H) and
  // Gamma = (1 - exp(-3H)) / 3 (the exact ZOH discretisation of the scalar plant):
  //   z+  = (Phi - 2 Kp Gamma) z + Ki Gamma xc + Kp Gamma r
  //   xc+ = -2 H z + xc + H r,   y = 2 z
  const double H = 0.1, Kp = 0.8, Ki = 2.5;
  const std::string xml = R"(<diagram name="mixed" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"  type="Constant" value="1"/>
  <block id="e"  type="Sum" signs="+-"/>
  <block id="zh" type="ZeroOrderHold" period="0.1"/>
  <block id="c"  type="DiscreteStateSpace" A="1" B="0.1" C="2.5" D="0.8" period="0.1"/>
  <block id="p"  type="TransferFcn" num="[2]" den="[1 3]"/>
  <connect from="r.out"  to="e.in1"/>
  <connect from="p.out"  to="e.in2"/>
  <connect from="e.out"  to="zh.in"/>
  <connect from="zh.out" to="c.in"/>
  <connect from="c.out"  to="p.in"/>
</diagram>)";
  const Linearized r = lin(xml, {"r.out"}, {"p.out"});
  const double phi = std::exp(-3 * H), gam = -std::expm1(-3 * H) / 3;
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << phi - 2 * Kp * gam, Ki * gam, -2 * H, 1;
  B << Kp * gam, H;
  C << 2, 0;
  CHECK(r.lm.sample_time == H);
  REQUIRE(r.lm.state_names.size() == 2);
  CHECK(r.lm.state_names[1] == "c.x");
  // 1e-10 relative: the composition is exact for linear blocks up to differencing rounding
  // (~1e-10 absolute on entries of order 1), the matrix exponential to ~1e-15.
  CHECK(max_abs_diff(r.lm.A, A) < 1e-10 * A.cwiseAbs().maxCoeff());
  CHECK(max_abs_diff(r.lm.B, B) < 1e-10 * B.cwiseAbs().maxCoeff());
  CHECK(max_abs_diff(r.lm.C, C) < 1e-10 * 2);
  CHECK(max_abs_diff(r.lm.D, Eigen::MatrixXd::Zero(1, 1)) < 1e-10);
}

TEST_CASE("linearize: --sample-time on a continuous diagram gives its ZOH discretisation") {
  const Linearized c = lin(kLoop, {"r.out"}, {"ss.out"});
  const Linearized d = lin(kLoop, {"r.out"}, {"ss.out"}, 0.0, 0.2);
  const engine::lti::Discrete z = engine::lti::c2d_zoh(dense(c.lm.A), dense(c.lm.B), 0.2);
  CHECK(d.lm.sample_time == 0.2);
  CHECK(max_abs_diff(d.lm.A, z.A) < 1e-12);
  CHECK(max_abs_diff(d.lm.B, z.B) < 1e-12);
  CHECK(max_abs_diff(d.lm.C, dense(c.lm.C)) == 0.0);
  CHECK(d.lm.state_names == c.lm.state_names);
}

TEST_CASE("linearize: the dense route refuses a discrete model") {
  const std::string xml = R"(<diagram name="d" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="c" type="Constant" value="1"/>
  <block id="d" type="UnitDelay" period="0.1" x0="0"/>
  <connect from="c.out" to="d.in"/>
</diagram>)";
  CHECK_THROWS_WITH_AS(lin(xml, {"c.out"}, {"d.out"}, 0.0, 0.0, Method::kDense),
                       doctest::Contains("the dense route linearizes continuous models only"),
                       engine::DiagramError);
}

TEST_CASE("linearize: a second-order plant under a sampled PI controller against scipy's cont2discrete") {
  // The reference numbers: tests/engine/linearize_scipy_reference.py (its docstring gives the
  // model). 1e-10 relative to the largest entry: the numeric local derivatives of these linear
  // blocks carry rounding only (~1e-11 here), the matrix exponential ~1e-15.
  const std::string xml = R"(<diagram name="pi2" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"  type="Constant" value="0.5"/>
  <block id="e"  type="Sum" signs="+-"/>
  <block id="zh" type="ZeroOrderHold" period="0.1"/>
  <block id="c"  type="DiscreteStateSpace" A="1" B="0.1" C="2.5" D="0.8" period="0.1"/>
  <block id="p"  type="StateSpace" A="[0 1; -2 -0.7]" B="[0; 1]" C="[1 0]" D="0"/>
  <connect from="r.out"  to="e.in1"/>
  <connect from="p.out"  to="e.in2"/>
  <connect from="e.out"  to="zh.in"/>
  <connect from="zh.out" to="c.in"/>
  <connect from="c.out"  to="p.in"/>
</diagram>)";
  Eigen::MatrixXd A(3, 3), B(3, 1), C(1, 3);
  A << 0.9863437052998418, 0.09625867111791606, 0.012193120267998401, -0.2695242791301649,
      0.9228644340030601, 0.2406466777947901, -0.1, -0.0, 1.0;
  B << 0.0039017984857594883, 0.07700693689433284, 0.1;
  C << 1, 0, 0;
  for (const double at : {0.0, 0.35}) {  // linear: the same model anywhere
    CAPTURE(at);
    const Linearized r = lin(xml, {"r.out"}, {"p.out"}, at);
    CHECK(r.lm.sample_time == 0.1);
    CHECK(r.lm.state_names == std::vector<std::string>{"p.x[1]", "p.x[2]", "c.x"});
    CHECK(max_abs_diff(r.lm.A, A) < 1e-10 * A.cwiseAbs().maxCoeff());
    CHECK(max_abs_diff(r.lm.B, B) < 1e-10 * B.cwiseAbs().maxCoeff());
    CHECK(max_abs_diff(r.lm.C, C) < 1e-10);
    CHECK(max_abs_diff(r.lm.D, Eigen::MatrixXd::Zero(1, 1)) < 1e-10);
  }
}

TEST_CASE("linearize: two ports of one block reading the same signal add their derivatives") {
  // s = x + x (both inputs of the Sum read x.out), p = x * x, x' = -s - 0.25 p:
  // A = -2 - 0.5 x = -2.5 at x = 1; the output p: C = 2 x = 2.
  const std::string xml = R"(<diagram name="twice" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="x" type="Integrator" x0="1"/>
  <block id="s" type="Sum" signs="++"/>
  <block id="p" type="Fcn" inputs="2" expr="u1*u2"/>
  <block id="f" type="Fcn" inputs="2" expr="-u1 - 0.25*u2"/>
  <connect from="x.out" to="s.in1"/>
  <connect from="x.out" to="s.in2"/>
  <connect from="x.out" to="p.in1"/>
  <connect from="x.out" to="p.in2"/>
  <connect from="s.out" to="f.in1"/>
  <connect from="p.out" to="f.in2"/>
  <connect from="f.out" to="x.in"/>
</diagram>)";
  check_against_dense(xml, {}, {"p.out"});
  const Linearized r = lin(xml, {}, {"p.out", "s.out"});
  Eigen::MatrixXd C(2, 1);
  C << 2, 2;
  CHECK(max_abs_diff(r.lm.A, Eigen::MatrixXd::Constant(1, 1, -2.5)) < 1e-8);
  CHECK(max_abs_diff(r.lm.C, C) < 1e-8);
}

TEST_CASE("linear_model_json: a sparse matrix is written as dense rows, its zeros as 0") {
  engine::LinearModel m;
  Eigen::MatrixXd A(2, 3);
  A << 0, 1.5, 0, -2, 0, 0.25;
  m.A = A.sparseView();
  REQUIRE(m.A.nonZeros() == 3);
  m.B.resize(2, 0);
  m.C.resize(0, 3);
  m.D.resize(0, 0);
  const std::string j = engine::linear_model_json(m);
  CHECK(j.find("\"A\": [\n    [0, 1.5, 0],\n    [-2, 0, 0.25]\n  ],") != std::string::npos);
}

TEST_CASE("linearize: at t = 0 the discrete outputs are those of the first major step") {
  // zh holds r = 2 from t = 0 (the first major step is a hit): y = zh^2, D = 2 zh = 4. Without
  // the hit at t = 0 the held value would be 0 and D = 0.
  const std::string xml = R"(<diagram name="zoh0" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="r"  type="Constant" value="2"/>
  <block id="zh" type="ZeroOrderHold" period="0.1"/>
  <block id="f"  type="Fcn" inputs="1" expr="u1^2"/>
  <connect from="r.out"  to="zh.in"/>
  <connect from="zh.out" to="f.in"/>
</diagram>)";
  const Linearized r = lin(xml, {"r.out"}, {"f.out"});
  CHECK(r.lm.sample_time == 0.1);
  CHECK(r.lm.state_names.empty());
  CHECK(max_abs_diff(r.lm.D, Eigen::MatrixXd::Constant(1, 1, 4.0)) < 1e-8);
}
