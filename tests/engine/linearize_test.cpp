// linearize(): A, B, C, D of continuous diagrams against matrices written by hand.
#include "engine/analysis/linearize.h"

#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "engine/infra/errors.h"
#include "engine/running/settings.h"
#include "engine/running/simulation.h"
#include "tests/support/run_diagram.h"

namespace {

struct Linearized {
  std::shared_ptr<const engine::CompiledDiagram> cd;
  engine::LinearModel lm;
};

Linearized lin(const std::string& xml, std::vector<std::string> inputs,
               std::vector<std::string> outputs, double at = 0.0) {
  Linearized r;
  r.cd = tests::compile_text(xml);
  const engine::RunSettings s =
      engine::resolve_settings(r.cd->source->settings, {}, r.cd->file);
  engine::LinearizeRequest q;
  q.inputs = std::move(inputs);
  q.outputs = std::move(outputs);
  q.at = at;
  r.lm = engine::linearize(r.cd, s, q);
  return r;
}

double max_abs_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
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
  CHECK(r.lm.B.col(0).isZero(0.0));
  CHECK(r.lm.D.col(0).isZero(0.0));
  CHECK(std::abs(r.lm.B(0, 1) + 1.0) < kLinearTol);  // x' = -(x + w)
  CHECK(std::abs(r.lm.D(0, 1) - 1.0) < kLinearTol);
  REQUIRE(r.lm.warnings.size() == 1);
  CHECK(r.lm.warnings[0].find("input 'g.out' reaches no state and no output") != std::string::npos);
}

TEST_CASE("linearize: a bad address, a time outside the run and a discrete diagram are refused") {
  const auto message = [](const std::string& xml, std::vector<std::string> in,
                          std::vector<std::string> out, double at = 0.0) -> std::string {
    try {
      lin(xml, std::move(in), std::move(out), at);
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
              {"c.out"}, {"d.out"});
  CHECK(m.find("continuous diagrams only") != std::string::npos);
  CHECK(m.find("'d'") != std::string::npos);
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
  m.A = Eigen::MatrixXd(1, 1);
  m.A << 0.1;
  m.B = Eigen::MatrixXd(1, 0);
  m.C = Eigen::MatrixXd(0, 1);
  m.D = Eigen::MatrixXd(0, 0);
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
