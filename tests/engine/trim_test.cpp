// trim(): operating points against closed forms (pendulum, first-order lag, discrete loop),
// points with no solution, located errors, and runs started from an operating point.
#include "engine/analysis/trim.h"

#include "engine/analysis/linearize.h"

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/infra/errors.h"
#include "engine/running/settings.h"
#include "engine/running/simulation.h"
#include "tests/support/run_diagram.h"

namespace {

std::string read_data(const std::string& name) {
  std::ifstream in(tests::source_path("tests/data/trim/" + name));
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The file's text with `from` replaced by `to` (once; it must be there).
std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

struct Trimmed {
  std::shared_ptr<const engine::CompiledDiagram> cd;
  engine::TrimResult r;
};

Trimmed trim_text(const std::string& xml, const engine::TrimRequest& q) {
  Trimmed t;
  t.cd = tests::compile_text(xml);
  t.r = engine::trim(t.cd, engine::resolve_settings(t.cd->source->settings, {}, t.cd->file), q);
  return t;
}

engine::TrimFix fix(const std::string& target, std::vector<double> v) {
  return {target, std::move(v), "--fix " + target};
}

const std::vector<double>& named(const engine::NamedValues& m, const std::string& key) {
  for (const auto& [k, v] : m)
    if (k == key) return v;
  FAIL("no key " << key);
  static const std::vector<double> none;
  return none;
}

// The pendulum's parameters (tests/data/trim/pendulum.xml).
constexpr double m = 0.5, l = 0.8, g = 9.81;
const double kPi = std::acos(-1.0);

// Newton stops at |f| <= 1e-12 (KINSOL's tolerance, 1e-3 of the accepted 1e-9); the states'
// error is |f| over the Jacobian's smallest singular value (about g/l ~ 12 and 1 here), far
// below the 1e-10 asked of the closed forms.
constexpr double kTol = 1e-10;

}  // namespace

TEST_CASE("trim: the hanging pendulum, the torque fixed at zero, from theta = 0.3") {
  engine::TrimRequest q;
  q.inputs = {"tau.out"};
  q.fix_inputs = {fix("tau.out", {0.0})};
  const Trimmed t = trim_text(read_data("pendulum.xml"), q);
  const engine::OperatingPoint& op = t.r.op;
  CHECK(op.converged);
  CHECK(op.method == "kinsol");
  CHECK(op.iterations > 0);
  CHECK(std::abs(named(op.states, "theta")[0]) < kTol);
  CHECK(std::abs(named(op.states, "omega")[0]) < kTol);
  CHECK(named(op.inputs, "tau.out")[0] == 0.0);
  CHECK(op.residual < 1e-9);
}

TEST_CASE("trim: the inverted pendulum (theta fixed at pi) needs no torque") {
  engine::TrimRequest q;
  q.inputs = {"tau.out"};
  q.fix_states = {fix("theta", {kPi})};
  const Trimmed t = trim_text(read_data("pendulum.xml"), q);
  CHECK(t.r.op.converged);
  CHECK(named(t.r.op.states, "theta")[0] == kPi);
  CHECK(std::abs(named(t.r.op.states, "omega")[0]) < kTol);
  CHECK(std::abs(named(t.r.op.inputs, "tau.out")[0] - m * g * l * std::sin(kPi)) < kTol);
}

TEST_CASE("trim: the pendulum held at pi/4 needs tau = m g l sin(pi/4), ID[k] fixes one element") {
  engine::TrimRequest q;
  q.inputs = {"tau.out"};
  q.fix_states = {fix("theta[1]", {kPi / 4})};
  q.outputs = {"acc.out"};
  const Trimmed t = trim_text(read_data("pendulum.xml"), q);
  CHECK(t.r.op.converged);
  CHECK(std::abs(named(t.r.op.inputs, "tau.out")[0] - m * g * l * std::sin(kPi / 4)) < kTol);
  CHECK(std::abs(named(t.r.op.states, "omega")[0]) < kTol);
  CHECK(std::abs(named(t.r.op.outputs, "acc.out")[0]) < 1e-9);
}

TEST_CASE("trim: more unknowns than equations (free torque, free angle): an equilibrium") {
  engine::TrimRequest q;
  q.inputs = {"tau.out"};
  const Trimmed t = trim_text(read_data("pendulum.xml"), q);
  const engine::OperatingPoint& op = t.r.op;
  CHECK(op.converged);
  CHECK(op.method == "gauss-newton");
  const double th = named(op.states, "theta")[0], tau = named(op.inputs, "tau.out")[0];
  CHECK(std::abs(tau - m * g * l * std::sin(th)) < kTol);  // the equilibrium condition
  CHECK(std::abs(named(op.states, "omega")[0]) < kTol);
}

TEST_CASE("trim: a first-order lag with its output fixed: u = y / K") {
  engine::TrimRequest q;
  q.inputs = {"u.out"};
  q.fix_outputs = {fix("y.out", {2.0})};
  const Trimmed t = trim_text(read_data("first_order.xml"), q);
  CHECK(t.r.op.converged);
  CHECK(std::abs(named(t.r.op.inputs, "u.out")[0] - 2.0 / 4.0) < kTol);
  CHECK(std::abs(named(t.r.op.states, "y")[0] - 2.0) < kTol);
  CHECK(std::abs(named(t.r.op.outputs, "y.out")[0] - 2.0) < kTol);
}

TEST_CASE("trim: a discrete loop's fixed point, and the input that holds another one") {
  SUBCASE("free: xd = c / (1 - a) = 2") {
    engine::TrimRequest q;
    const Trimmed t = trim_text(read_data("discrete.xml"), q);
    CHECK(t.r.op.converged);
    CHECK(std::abs(named(t.r.op.states, "d")[0] - 2.0) < kTol);
  }
  SUBCASE("xd fixed at 4: u = 4 (1 - a) - c = 1") {
    engine::TrimRequest q;
    q.inputs = {"u.out"};
    q.fix_states = {fix("d", {4.0})};
    const Trimmed t = trim_text(read_data("discrete.xml"), q);
    CHECK(t.r.op.converged);
    CHECK(std::abs(named(t.r.op.inputs, "u.out")[0] - 1.0) < kTol);
  }
}

TEST_CASE("trim: no equilibrium (x' = 1 + u^2): not converged, the residual and the closest point") {
  SUBCASE("with a free input: the least-squares point u = 0, residual 1") {
    engine::TrimRequest q;
    q.inputs = {"u.out"};
    const Trimmed t = trim_text(read_data("drift.xml"), q);
    CHECK_FALSE(t.r.op.converged);
    CHECK(std::abs(t.r.op.residual - 1.0) < 1e-12);
    CHECK(std::abs(named(t.r.op.inputs, "u.out")[0]) < 1e-6);
    REQUIRE_FALSE(t.r.worst.empty());
    CHECK(t.r.worst.front() == "d/dt x.x = 1");
  }
  SUBCASE("square but singular (x' = 1): KINSOL stops, the residual stays 1") {
    engine::TrimRequest q;
    const Trimmed t = trim_text(read_data("drift.xml"), q);
    CHECK_FALSE(t.r.op.converged);
    CHECK(t.r.op.residual == doctest::Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("trim: located errors for fixes that name nothing") {
  const auto cd = tests::compile_text(read_data("pendulum.xml"), "pendulum.xml");
  const engine::RunSettings s = engine::resolve_settings(cd->source->settings, {}, cd->file);
  const auto message = [&](const engine::TrimRequest& q) -> std::string {
    try {
      engine::trim(cd, s, q);
    } catch (const engine::DiagramError& e) {
      return e.what();
    }
    return "(no error)";
  };
  engine::TrimRequest q;
  q.fix_states = {{"nosuch", {0.0}, "--fix-state nosuch=0"}};
  CHECK(message(q).find("--fix-state nosuch=0: no block 'nosuch' in the diagram") != std::string::npos);
  q.fix_states = {{"theta[2]", {0.0}, "--fix-state theta[2]=0"}};
  CHECK(message(q).find("block 'theta' has 1 state; [2] is out of range") != std::string::npos);
  q.fix_states = {{"theta[0]", {0.0}, "--fix-state theta[0]=0"}};
  CHECK(message(q).find("[0] is out of range") != std::string::npos);
  q.fix_states = {{"tau", {0.0}, "--fix-state tau=0"}};
  CHECK(message(q).find("block 'tau' has no states") != std::string::npos);
  q.fix_states = {{"theta", {0.0, 1.0}, "--fix-state theta=[0,1]"}};
  CHECK(message(q).find("has 1 element but 2 values are given") != std::string::npos);
  q.fix_states.clear();
  q.fix_inputs = {{"tau.out", {0.0}, "--fix-input tau.out=0"}};
  CHECK(message(q).find("'tau.out' is not among the --input points") != std::string::npos);
  q.fix_inputs.clear();
  q.fix_outputs = {{"theta.x", {0.0}, "--fix-output theta.x=0"}};
  CHECK(message(q).find("--fix-output theta.x=0: 'theta.x' is no signal") != std::string::npos);
  CHECK(message(q).find("pendulum.xml") != std::string::npos);
}

TEST_CASE("parse_trim_value: numbers, expressions, lists, anything else named") {
  CHECK(engine::parse_trim_value("--fix-state p=V", "2.5") == std::vector<double>{2.5});
  CHECK(engine::parse_trim_value("--fix-state p=V", "pi/4") == std::vector<double>{kPi / 4});
  CHECK(engine::parse_trim_value("--fix-state p=V", "[0, 1]") == std::vector<double>{0.0, 1.0});
  CHECK_THROWS_WITH_AS(engine::parse_trim_value("--fix-state p=abc", "abc"),
                       doctest::Contains("--fix-state p=abc: 'abc' is not a value"),
                       std::invalid_argument);
}

TEST_CASE("operating_point_json: the keys, a scalar input as a number, states as lists") {
  engine::OperatingPoint op;
  op.states = {{"theta", {0.25}}};
  op.inputs = {{"tau.out", {1.5}}};
  op.outputs = {{"y.out", {2.0, 3.0}}};
  op.residual = 1e-13;
  op.converged = true;
  op.iterations = 3;
  op.method = "kinsol";
  CHECK(engine::operating_point_json(op) ==
        "{\n  \"states\": {\n    \"theta\": [0.25]\n  },\n  \"inputs\": {\n    \"tau.out\": 1.5\n"
        "  },\n  \"outputs\": {\n    \"y.out\": [2, 3]\n  },\n  \"residual\": 1e-13,\n"
        "  \"t\": 0,\n  \"converged\": true,\n  \"iterations\": 3,\n  \"method\": \"kinsol\"\n}\n");
}

TEST_CASE("a run started from an operating point stays there, the op is checked against the diagram") {
  // The pendulum held at pi/4 by a constant torque: the torque goes into the diagram's
  // Constant (a run has no input points), the states into Simulation::set_initial_state.
  const double tau = m * g * l * std::sin(kPi / 4);
  engine::TrimRequest q;
  q.inputs = {"tau.out"};
  q.fix_states = {fix("theta", {kPi / 4})};
  const Trimmed t = trim_text(read_data("pendulum.xml"), q);
  REQUIRE(t.r.op.converged);
  REQUIRE(std::abs(named(t.r.op.inputs, "tau.out")[0] - tau) < kTol);

  std::ostringstream value;
  value.precision(17);
  value << named(t.r.op.inputs, "tau.out")[0];
  const auto cd = tests::compile_text(
      with(read_data("pendulum.xml"), R"(id="tau"   type="Constant" value="0")",
           R"(id="tau"   type="Constant" value=")" + value.str() + "\""),
      "pendulum.xml");
  const engine::RunSettings s = engine::resolve_settings(cd->source->settings, {}, cd->file);
  const auto [x0, xd0] = engine::initial_state_of(*cd, t.r.op, "op.json");
  engine::Simulation sim(cd, s);
  sim.set_initial_state(x0, xd0);
  const engine::RunResult r = sim.run();
  REQUIRE(r.completed);
  const Eigen::VectorXd th = r.log.column("theta"), om = r.log.column("omega");
  REQUIRE(th.size() == 41);
  // The equilibrium is stable (b > 0) and exact to the trim's 1e-12 residual; the solver's
  // own error (rtol 1e-10) on a constant solution stays far below 1e-9.
  CHECK((th.array() - kPi / 4).abs().maxCoeff() < 1e-9);
  CHECK(om.cwiseAbs().maxCoeff() < 1e-9);

  SUBCASE("without the hook the run starts at the diagram's theta = 0.3") {
    engine::Simulation plain(cd, s);
    const engine::RunResult r2 = plain.run();
    CHECK(r2.log.column("theta")[0] == 0.3);
  }
  SUBCASE("an op that does not fit the diagram: the file and the key named") {
    engine::OperatingPoint bad = t.r.op;
    bad.states.emplace_back("nosuch", std::vector<double>{0.0});
    CHECK_THROWS_WITH(engine::initial_state_of(*cd, bad, "op.json"),
                      doctest::Contains("op.json: \"states\" \"nosuch\": no block of that id"));
    bad = t.r.op;
    bad.states[0].second.push_back(1.0);
    CHECK_THROWS_WITH(engine::initial_state_of(*cd, bad, "op.json"),
                      doctest::Contains("the block has 1 state but 2 values are given"));
    bad = t.r.op;
    bad.states.pop_back();
    CHECK_THROWS_WITH(engine::initial_state_of(*cd, bad, "op.json"),
                      doctest::Contains("\"states\" has no \""));
  }
}

TEST_CASE("linearize at an operating point: its states, and its inputs added to their signals") {
  // x = 4 needs u + u^2/2 = 4, u = 2; there A = -1, B = 1 + u = 3 (1 at the diagram's own
  // u = 0, so B tells whether the op's input was applied). Central differences of a quadratic
  // have no truncation error: rounding only, ~eps |f| / h ~ 1e-10; 1e-8 leaves margin.
  engine::TrimRequest q;
  q.inputs = {"u.out"};
  q.fix_outputs = {fix("x.out", {4.0})};
  const Trimmed t = trim_text(read_data("quadratic_input.xml"), q);
  REQUIRE(t.r.op.converged);
  CHECK(std::abs(named(t.r.op.inputs, "u.out")[0] - 2.0) < kTol);
  engine::LinearizeRequest lq;
  lq.inputs = {"u.out"};
  lq.outputs = {"f.out"};
  lq.op = t.r.op;
  const engine::RunSettings s = engine::resolve_settings(t.cd->source->settings, {}, t.cd->file);
  const engine::LinearModel lm = engine::linearize(t.cd, s, lq);
  CHECK(lm.x[0] == doctest::Approx(4.0).epsilon(1e-12));
  CHECK(std::abs(lm.A.coeff(0, 0) + 1.0) < 1e-8);
  CHECK(std::abs(lm.B.coeff(0, 0) - 3.0) < 1e-8);
  CHECK(std::abs(lm.D.coeff(0, 0) - 3.0) < 1e-8);
  CHECK(std::abs(lm.C.coeff(0, 0) + 1.0) < 1e-8);
}

TEST_CASE("trim: a block's state vector: ID[k] fixes one element, a list fixes them all") {
  // x1' = -x1 + u, x2' = -2 x2 + u: x2 = 0.5 needs u = 1, and then x1 = 1.
  const std::string xml = R"(<diagram name="ss" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="u"  type="Constant" value="0"/>
  <block id="ss" type="StateSpace" A="[-1 0; 0 -2]" B="[1; 1]" C="[1 0]" D="0"/>
  <connect from="u.out" to="ss.in"/>
</diagram>)";
  SUBCASE("ss[2] = 0.5: as many unknowns (x1, u) as equations, KINSOL") {
    engine::TrimRequest q;
    q.inputs = {"u.out"};
    q.fix_states = {fix("ss[2]", {0.5})};
    const Trimmed t = trim_text(xml, q);
    CHECK(t.r.op.converged);
    CHECK(t.r.op.method == "kinsol");
    const std::vector<double>& x = named(t.r.op.states, "ss");
    REQUIRE(x.size() == 2);
    CHECK(std::abs(x[0] - 1.0) < kTol);
    CHECK(x[1] == 0.5);
    CHECK(std::abs(named(t.r.op.inputs, "u.out")[0] - 1.0) < kTol);
  }
  SUBCASE("ss = [1, 0.5]: one unknown, two equations (consistent), Gauss-Newton") {
    engine::TrimRequest q;
    q.inputs = {"u.out"};
    q.fix_states = {fix("ss", {1.0, 0.5})};
    const Trimmed t = trim_text(xml, q);
    CHECK(t.r.op.converged);
    CHECK(t.r.op.method == "gauss-newton");
    CHECK(std::abs(named(t.r.op.inputs, "u.out")[0] - 1.0) < kTol);
  }
  SUBCASE("ss = [1, 0.25]: inconsistent, the least-squares u and the residual") {
    // min over u of (u - 1)^2 + (u - 0.5)^2: u = 0.75, residuals 0.25 and 0.25.
    engine::TrimRequest q;
    q.inputs = {"u.out"};
    q.fix_states = {fix("ss", {1.0, 0.25})};
    const Trimmed t = trim_text(xml, q);
    CHECK_FALSE(t.r.op.converged);
    CHECK(std::abs(named(t.r.op.inputs, "u.out")[0] - 0.75) < 1e-10);
    CHECK(std::abs(t.r.op.residual - 0.25) < 1e-10);
    CHECK(t.r.worst.size() == 2);
  }
}

TEST_CASE("trim: a full Newton step where the diagram fails (sqrt of a negative) is shortened") {
  // x' = sqrt(x) - 1 from x = 9: Newton's first step lands at x = -3, where the derivative is
  // not finite; the line search takes a shorter step and the iteration reaches x = 1. The
  // residual's 1e-12 bounds x's error by 2e-12 (|f'| = 1/2 there).
  const std::string xml = R"(<diagram name="sq" t_end="1" solver="cvode-bdf" rtol="1e-8" atol="1e-10" output_step="0.1">
  <block id="u"  type="Constant" value="0"/>
  <block id="f"  type="Fcn" inputs="2" expr="sqrt(u1) - 1 + 0*u2"/>
  <block id="x"  type="Integrator" x0="9"/>
  <connect from="x.out" to="f.in1"/>
  <connect from="u.out" to="f.in2"/>
  <connect from="f.out" to="x.in"/>
</diagram>)";
  SUBCASE("KINSOL (one unknown, one equation)") {
    const Trimmed t = trim_text(xml, {});
    CHECK(t.r.op.converged);
    CHECK(std::abs(named(t.r.op.states, "x")[0] - 1.0) < 1e-10);
  }
  SUBCASE("Gauss-Newton (a free input that changes nothing: two unknowns)") {
    engine::TrimRequest q;
    q.inputs = {"u.out"};
    const Trimmed t = trim_text(xml, q);
    CHECK(t.r.op.converged);
    CHECK(t.r.op.method == "gauss-newton");
    CHECK(std::abs(named(t.r.op.states, "x")[0] - 1.0) < 1e-10);
  }
}

TEST_CASE("trim: a continuous plant under a discrete integral controller, the run from it stays") {
  // p' = -p + k, k+ = k + 0.1 (r - p), r = 2: the fixed point p = k = 2.
  const std::string xml = R"(<diagram name="mixed" t_end="1" solver="cvode-bdf" rtol="1e-10" atol="1e-12" output_step="0.1">
  <block id="r"   type="Constant" value="2"/>
  <block id="e"   type="Sum" signs="+-"/>
  <block id="k"   type="DiscreteStateSpace" A="[1]" B="[0.1]" C="[1]" D="0" period="0.1"/>
  <block id="p"   type="Integrator" x0="0"/>
  <block id="pf"  type="Fcn" inputs="2" expr="-u1 + u2"/>
  <connect from="r.out" to="e.in1"/>
  <connect from="p.out" to="e.in2"/>
  <connect from="e.out" to="k.in"/>
  <connect from="p.out" to="pf.in1"/>
  <connect from="k.out" to="pf.in2"/>
  <connect from="pf.out" to="p.in"/>
  <log signal="p.out" name="p"/>
  <log signal="k.out" name="k"/>
</diagram>)";
  const Trimmed t = trim_text(xml, {});
  REQUIRE(t.r.op.converged);
  CHECK(std::abs(named(t.r.op.states, "p")[0] - 2.0) < kTol);
  CHECK(std::abs(named(t.r.op.states, "k")[0] - 2.0) < kTol);

  const auto [x0, xd0] = engine::initial_state_of(*t.cd, t.r.op, "op.json");
  REQUIRE(xd0.size() == 1);
  engine::Simulation sim(t.cd, engine::resolve_settings(t.cd->source->settings, {}, t.cd->file));
  sim.set_initial_state(x0, xd0);
  const engine::RunResult r = sim.run();
  REQUIRE(r.completed);
  // From the diagram's own start (p = k = 0) both would rise towards 2 over many periods.
  CHECK((r.log.column("p").array() - 2.0).abs().maxCoeff() < 1e-9);
  CHECK((r.log.column("k").array() - 2.0).abs().maxCoeff() < 1e-9);
}
