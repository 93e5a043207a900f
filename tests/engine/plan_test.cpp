// The execution plan's devirtualised kernels against the generic calc functions:
// random diagrams of the primitives, from a fixed seed, run both ways; the logs
// must be equal to the last bit (same kernel code, same order, same solver path).

#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/running/simulation.h"
#include "tests/support/run_diagram.h"

namespace {

struct Sig {
  std::string addr;
  int size;
};

// The random numbers both generators draw: picks and coefficients in [-1, 1] printed to 17
// digits (so the XML holds the exact double).
struct RandomSource {
  std::mt19937 rng;
  std::uniform_real_distribution<double> coef{-1.0, 1.0};
  explicit RandomSource(unsigned seed) : rng(seed) {}
  int pick(int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); }
  std::string num() {
    std::ostringstream os;
    os.precision(17);
    os << coef(rng);
    return os.str();
  }
};

// The <diagram> line of a generated diagram: BDF at rtol 1e-6 to t = 0.5 s.
std::string diagram_header(const std::string& name) {
  return "<diagram name=\"" + name + "\" t_end=\"0.5\" solver=\"cvode-bdf\" rtol=\"1e-6\" " +
         "atol=\"1e-8\" output_step=\"0.05\">\n";
}

// A random diagram: `states` 3-element integrators, a clock and a constant, then `blocks`
// primitives each reading earlier signals (so the only cycles run through integrators).
std::string random_diagram(unsigned seed, int states, int blocks) {
  RandomSource src(seed);
  auto& rng = src.rng;
  auto pick = [&](int n) { return src.pick(n); };
  auto num = [&] { return src.num(); };
  std::ostringstream xml;
  xml << diagram_header("random_" + std::to_string(seed));
  std::vector<Sig> pool, vec3;
  auto add = [&](const std::string& addr, int size) {
    pool.push_back({addr, size});
    if (size == 3) vec3.push_back({addr, size});
  };
  for (int i = 0; i < states; ++i) {
    xml << "<block id=\"x" << i << "\" type=\"Integrator\" x0=\"[" << num() << " " << num() << " "
        << num() << "]\"/>\n";
    add("x" + std::to_string(i) + ".out", 3);
  }
  xml << "<block id=\"clk\" type=\"Clock\"/>\n<block id=\"c\" type=\"Constant\" value=\"[1.5 2 "
         "-2.5]\"/>\n";
  add("clk.out", 1);
  add("c.out", 3);
  std::vector<std::string> conns;
  auto connect = [&](const std::string& from, const std::string& to) {
    conns.push_back("<connect from=\"" + from + "\" to=\"" + to + "\"/>");
  };
  auto any3 = [&] { return vec3[pick(static_cast<int>(vec3.size()))].addr; };
  for (int b = 0; b < blocks; ++b) {
    const std::string id = "b" + std::to_string(b);
    switch (pick(10)) {
      case 0:
        xml << "<block id=\"" << id << "\" type=\"Gain\" k=\"" << num() << "\"/>\n";
        connect(pool[pick(static_cast<int>(pool.size()))].addr, id + ".in");
        add(id + ".out", 0);  // shape of the input: fixed below
        pool.back().size = -1;
        break;
      case 1:
        xml << "<block id=\"" << id << "\" type=\"Gain\" k=\"[" << num() << " " << num() << " "
            << num() << "]\"/>\n";
        connect(rng() % 3 == 0 ? "clk.out" : any3(), id + ".in");
        add(id + ".out", 3);
        break;
      case 2:
        xml << "<block id=\"" << id << "\" type=\"Gain\" k=\"[" << num() << " " << num() << " "
            << num() << "; " << num() << " " << num() << " " << num() << "; " << num() << " "
            << num() << " " << num() << "]\"/>\n";
        connect(any3(), id + ".in");
        add(id + ".out", 3);
        break;
      case 3: {
        const int n = 1 + pick(3);
        std::string signs;
        for (int k = 0; k < n; ++k) signs += rng() % 2 ? '+' : '-';
        xml << "<block id=\"" << id << "\" type=\"Sum\" signs=\"" << signs << "\"/>\n";
        for (int k = 0; k < n; ++k)
          connect(k > 0 && rng() % 4 == 0 ? "clk.out" : any3(),
                  id + (n == 1 ? std::string(".in") : ".in" + std::to_string(k + 1)));
        add(id + ".out", n == 1 ? 1 : 3);
        break;
      }
      case 4:
        xml << "<block id=\"" << id << "\" type=\"Product\" ops=\"*/\"/>\n";
        connect(any3(), id + ".in1");
        connect("c.out", id + ".in2");  // divides by a constant away from zero
        add(id + ".out", 3);
        break;
      case 5: {
        xml << "<block id=\"" << id << "\" type=\"Mux\" inputs=\"2\"/>\n";
        xml << "<block id=\"" << id << "d\" type=\"Demux\" outputs=\"2\"/>\n";
        xml << "<block id=\"" << id << "s\" type=\"Selector\" indices=\"[6 1 3]\"/>\n";
        connect(any3(), id + ".in1");
        connect(any3(), id + ".in2");
        connect(id + ".out", id + "d.in");
        connect(id + ".out", id + "s.in");
        add(id + "d.out1", 3);
        add(id + "d.out2", 3);
        add(id + "s.out", 3);
        break;
      }
      case 6:
        xml << "<block id=\"" << id << "\" type=\"Saturation\" lower=\"-0.5\" upper=\"[0.5 0.25 "
                                       "1]\"/>\n";
        connect(any3(), id + ".in");
        add(id + ".out", 3);
        break;
      case 7:
        xml << "<block id=\"" << id << "\" type=\"ZeroOrderHold\" period=\"0.1\"/>\n";
        connect(any3(), id + ".in");
        add(id + ".out", 3);
        break;
      case 8:
        xml << "<block id=\"" << id << "\" type=\"UnitDelay\" period=\"0.1\" x0=\"[0 1 2]\"/>\n";
        connect(any3(), id + ".in");
        add(id + ".out", 3);
        break;
      default:
        xml << "<block id=\"" << id << "\" type=\"Product\" ops=\"**\"/>\n";
        connect(any3(), id + ".in1");
        connect(rng() % 2 ? "clk.out" : any3(), id + ".in2");
        add(id + ".out", 3);
        break;
    }
    if (pool.back().size == -1) pool.pop_back();  // scalar-gain outputs: not reused (shape)
  }
  // Each integrator integrates a bounded signal: a saturated random 3-vector.
  for (int i = 0; i < states; ++i) {
    const std::string id = "sat" + std::to_string(i);
    xml << "<block id=\"" << id << "\" type=\"Saturation\" lower=\"-1\" upper=\"1\"/>\n";
    connect(any3(), id + ".in");
    connect(id + ".out", "x" + std::to_string(i) + ".in");
  }
  for (const auto& c : conns) xml << c << "\n";
  for (std::size_t k = 0; k < pool.size(); ++k)
    xml << "<log signal=\"" << pool[k].addr << "\" name=\"s" << k << "\"/>\n";
  xml << "</diagram>\n";
  return xml.str();
}

// A random diagram of scalar primitives and mixed widths, for the plan's specialised steps
// (scalar gain, two- and three-input sums and products with scalar broadcast, Mux of scalars,
// Demux with given widths, Selector, scalar saturation, unlimited and limited integrators).
std::string random_scalar_diagram(unsigned seed, int states, int blocks) {
  RandomSource src(seed);
  auto& rng = src.rng;
  auto pick = [&](int n) { return src.pick(n); };
  auto num = [&] { return src.num(); };
  std::ostringstream xml;
  xml << diagram_header("scalar_" + std::to_string(seed));
  std::vector<std::string> s1, s2;  // scalar and 2-element signals
  for (int i = 0; i < states; ++i) {
    xml << "<block id=\"x" << i << "\" type=\"Integrator\" x0=\"" << num() << "\""
        << (i % 3 == 2 ? " lower=\"-2\" upper=\"2\"" : "") << "/>\n";
    s1.push_back("x" + std::to_string(i) + ".out");
  }
  xml << "<block id=\"clk\" type=\"Clock\"/>\n<block id=\"c\" type=\"Constant\" value=\"1.25\"/>\n"
      << "<block id=\"c2\" type=\"Constant\" value=\"[2 -1.5]\"/>\n";
  s1.push_back("clk.out");
  s2.push_back("c2.out");
  std::vector<std::string> conns;
  auto connect = [&](const std::string& from, const std::string& to) {
    conns.push_back("<connect from=\"" + from + "\" to=\"" + to + "\"/>");
  };
  auto any1 = [&] { return s1[pick(static_cast<int>(s1.size()))]; };
  auto any2 = [&] { return s2[pick(static_cast<int>(s2.size()))]; };
  for (int b = 0; b < blocks; ++b) {
    const std::string id = "b" + std::to_string(b);
    switch (pick(8)) {
      case 0:
        xml << "<block id=\"" << id << "\" type=\"Gain\" k=\"" << num() << "\"/>\n";
        connect(any1(), id + ".in");
        s1.push_back(id + ".out");
        break;
      case 1: {
        const int n = 2 + pick(2);
        std::string signs;
        for (int k = 0; k < n; ++k) signs += rng() % 2 ? '+' : '-';
        xml << "<block id=\"" << id << "\" type=\"Sum\" signs=\"" << signs << "\"/>\n";
        const bool wide = rng() % 3 == 0;  // a 2-vector sum with scalar inputs broadcast
        for (int k = 0; k < n; ++k)
          connect(wide && k == 0 ? any2() : any1(), id + ".in" + std::to_string(k + 1));
        (wide ? s2 : s1).push_back(id + ".out");
        break;
      }
      case 2: {
        const int n = 2 + pick(2);
        std::string ops;
        for (int k = 0; k < n; ++k) ops += k > 0 && rng() % 2 ? '/' : '*';
        xml << "<block id=\"" << id << "\" type=\"Product\" ops=\"" << ops << "\"/>\n";
        const bool wide = rng() % 3 == 0;
        for (int k = 0; k < n; ++k)  // divides only by constants away from zero
          connect(ops[k] == '/' ? (wide && rng() % 2 ? "c2.out" : "c.out")
                                : (wide && k == 0 ? any2() : any1()),
                  id + ".in" + std::to_string(k + 1));
        (wide ? s2 : s1).push_back(id + ".out");
        break;
      }
      case 3:
        xml << "<block id=\"" << id << "\" type=\"Mux\" inputs=\"3\"/>\n";
        xml << "<block id=\"" << id << "d\" type=\"Demux\" widths=\"[2 1]\"/>\n";
        xml << "<block id=\"" << id << "s\" type=\"Selector\" indices=\"[3 1]\"/>\n";
        for (int k = 1; k <= 3; ++k) connect(any1(), id + ".in" + std::to_string(k));
        connect(id + ".out", id + "d.in");
        connect(id + ".out", id + "s.in");
        s2.push_back(id + "d.out1");
        s1.push_back(id + "d.out2");
        s2.push_back(id + "s.out");
        break;
      case 4:
        xml << "<block id=\"" << id << "\" type=\"Saturation\" lower=\"-0.5\" upper=\"0.5\"/>\n";
        connect(any1(), id + ".in");
        s1.push_back(id + ".out");
        break;
      case 5:
        xml << "<block id=\"" << id << "\" type=\"Gain\" k=\"[" << num() << " " << num()
            << "]\"/>\n";
        connect(rng() % 2 ? any1() : any2(), id + ".in");
        s2.push_back(id + ".out");
        break;
      case 6:
        xml << "<block id=\"" << id << "\" type=\"Sum\" signs=\"-\"/>\n";  // a reduction
        connect(any2(), id + ".in");
        s1.push_back(id + ".out");
        break;
      default:
        xml << "<block id=\"" << id << "\" type=\"Demux\" widths=\"[1 1]\"/>\n";
        connect(any2(), id + ".in");
        s1.push_back(id + ".out1");
        s1.push_back(id + ".out2");
        break;
    }
  }
  for (int i = 0; i < states; ++i) {
    const std::string id = "sat" + std::to_string(i);
    xml << "<block id=\"" << id << "\" type=\"Saturation\" lower=\"-1\" upper=\"1\"/>\n";
    connect(any1(), id + ".in");
    connect(id + ".out", "x" + std::to_string(i) + ".in");
  }
  for (const auto& c : conns) xml << c << "\n";
  int k = 0;
  for (const auto& a : s1) xml << "<log signal=\"" << a << "\" name=\"s" << k++ << "\"/>\n";
  for (const auto& a : s2) xml << "<log signal=\"" << a << "\" name=\"s" << k++ << "\"/>\n";
  xml << "</diagram>\n";
  return xml.str();
}

// Runs `xml` through the plan and through the generic calc functions: equal to the last bit.
void check_plan_equals_generic(const std::string& xml) {
  const tests::Run fast = tests::run_text(xml);
  REQUIRE(fast.result.completed);
  REQUIRE(fast.compiled->plan.fast_steps > 0);  // the plan did run kernels
  engine::RunSettings generic = fast.result.settings;
  generic.generic_calc = true;
  engine::Simulation sim(fast.compiled, generic);
  const engine::RunResult slow = sim.run();
  REQUIRE(slow.completed);
  REQUIRE(slow.log.data.size() == fast.result.log.data.size());
  CHECK(std::memcmp(slow.log.data.data(), fast.result.log.data.data(),
                    slow.log.data.size() * sizeof(double)) == 0);
  CHECK(slow.stats.rhs_calls == fast.result.stats.rhs_calls);
}

}  // namespace

TEST_CASE("ExecPlan kernels equal the generic calc functions to the last bit, random diagrams") {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const std::string xml = random_diagram(seed, 4, 40);
    INFO("seed " << seed << "\n" << xml);
    check_plan_equals_generic(xml);
  }
}

TEST_CASE("ExecPlan specialised steps equal the generic calc functions, scalar and mixed widths") {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const std::string xml = random_scalar_diagram(seed, 5, 60);
    INFO("seed " << seed << "\n" << xml);
    check_plan_equals_generic(xml);
  }
}

TEST_CASE("ExecPlan: the common primitives become specialised steps, not calc calls") {
  const tests::Run r = tests::run_text(random_scalar_diagram(3, 5, 60));
  REQUIRE(r.result.completed);
  const engine::ExecPlan& p = r.compiled->plan;
  int generic = 0, kernel = 0;
  for (const engine::PlanStep& s : p.minor) {
    generic += s.op == engine::PlanOp::kGeneric;
    kernel += s.op == engine::PlanOp::kKernel;
  }
  // Only the Clock is generic; the one-input Sums (reductions) run the general kernel.
  CHECK(generic == 1);
  int row_kernel = 0;  // the output rows' steps (when fewer than all) have their own
  for (const engine::PlanStep& s : p.rows) row_kernel += s.op == engine::PlanOp::kKernel;
  CHECK(kernel > 0);
  CHECK(kernel + row_kernel == static_cast<int>(p.kernels.size()));
  int generic_derivatives = 0, derivatives = 0;  // derivatives: outputs, batched or not
  for (const engine::PlanStep& s : p.derivatives) {
    generic_derivatives += s.op == engine::PlanOp::kGeneric;
    derivatives += s.op == engine::PlanOp::kBatch ? p.batches[s.a].count : 1;
  }
  CHECK(generic_derivatives == 1);  // x2, the limited integrator (of x0..x4)
  CHECK(derivatives == 5);
}

TEST_CASE("ExecPlan: a Demux into equal parts is a copy step, not a calc call") {
  // random_diagram's Demux splits a 6-vector into two 3-vectors ("outputs", no widths): the
  // part's offset is its index times the compiled width (KernelOp::kCopyInput, i1).
  const tests::Run r = tests::run_text(random_diagram(3, 4, 40));
  REQUIRE(r.result.completed);
  const engine::ExecPlan& p = r.compiled->plan;
  int demux = 0;
  for (const engine::BlockLayout& L : r.compiled->tables.blocks)
    demux += L.block->type() == "Demux";
  REQUIRE(demux > 0);
  for (const engine::PlanGeneric& g : p.generics) {
    INFO("generic step of " << g.block->type());
    CHECK(g.block->type() != "Demux");
  }
}

namespace {

// `branches` parallel first-order lags x_i' = (k_i (u_i - x_i)) / c, u_0 = clock, u_i = x_{i-1}:
// per branch one Integrator, a Sum "+-", a Gain and a Product "*/" by a constant, so the plan
// has runs of independent scalar steps of one opcode (batches). uniform: every k_i equal.
std::string lag_branches(int branches, bool uniform) {
  std::ostringstream xml;
  xml.precision(17);
  xml << "<diagram name=\"lags\" t_end=\"1\" solver=\"cvode-bdf\" rtol=\"1e-6\" atol=\"1e-8\" "
         "output_step=\"0.1\">\n<block id=\"clk\" type=\"Clock\"/>\n"
         "<block id=\"c\" type=\"Constant\" value=\"0.5\"/>\n";
  for (int i = 0; i < branches; ++i) {
    const std::string n = std::to_string(i);
    xml << "<block id=\"x" << n << "\" type=\"Integrator\" x0=\"" << 0.1 * i << "\"/>\n"
        << "<block id=\"e" << n << "\" type=\"Sum\" signs=\"+-\"/>\n"
        << "<block id=\"k" << n << "\" type=\"Gain\" k=\"" << (uniform ? 2.0 : 1.0 + 0.37 * i)
        << "\"/>\n<block id=\"p" << n << "\" type=\"Product\" ops=\"*/\"/>\n"
        << "<connect from=\"" << (i == 0 ? std::string("clk") : "x" + std::to_string(i - 1))
        << ".out\" to=\"e" << n << ".in1\"/>\n<connect from=\"x" << n << ".out\" to=\"e" << n
        << ".in2\"/>\n<connect from=\"e" << n << ".out\" to=\"k" << n << ".in\"/>\n"
        << "<connect from=\"k" << n << ".out\" to=\"p" << n << ".in1\"/>\n"
        << "<connect from=\"c.out\" to=\"p" << n << ".in2\"/>\n"
        << "<connect from=\"p" << n << ".out\" to=\"x" << n << ".in\"/>\n"
        << "<log signal=\"x" << n << ".out\" name=\"x" << n << "\"/>\n"
        << "<log signal=\"p" << n << ".out\" name=\"p" << n << "\"/>\n";
  }
  xml << "</diagram>\n";
  return xml.str();
}

}  // namespace

TEST_CASE("ExecPlan batches: independent scalar steps of one opcode run as one loop, bit for bit") {
  int strided = 0, gathered = 0, uniform = 0;
  const auto count_kinds = [&](const engine::ExecPlan& p) {
    for (const engine::PlanBatch& b : p.batches) {
      (b.strided ? strided : gathered) += 1;
      uniform += b.uniform;
    }
  };
  for (const bool same_k : {true, false}) {
    const std::string xml = lag_branches(40, same_k);
    INFO("uniform gains: " << same_k);
    check_plan_equals_generic(xml);
    const tests::Run r = tests::run_text(xml);
    REQUIRE(r.result.completed);
    const engine::ExecPlan& p = r.compiled->plan;
    // Every output but the clock's is a scalar primitive: the minor steps are the clock
    // (generic) and four batches, the Integrator outputs (level 0, with the clock), the Sums
    // (level 1), Gains (2) and Products (3); the derivatives are one batch of copies.
    CHECK(p.batched_steps == 40 * 5);
    CHECK(p.derivatives.size() == 1);
    CHECK(p.minor.size() == 1 + 4);
    count_kinds(p);
  }
  // The random scalar diagrams scatter their outputs: their batches gather by index.
  for (unsigned seed = 1; seed <= 12; ++seed)
    count_kinds(tests::run_text(random_scalar_diagram(seed, 5, 60)).compiled->plan);
  CHECK(strided > 0);
  CHECK(gathered > 0);
  CHECK(uniform > 0);
}

TEST_CASE("a major step reuses the zero-crossing evaluation's outputs at its point, bit for bit") {
  // Zero crossings (a saturation and a limited integrator) make CVODE evaluate the outputs at
  // every step's end; a 20 Hz unit delay makes sample hits, at which the step must compute.
  const std::string xml = R"(<diagram name="reuse" t_end="2" solver="cvode-bdf" rtol="1e-8"
      atol="1e-10" output_step="0.01">
    <block id="src" type="Sine" amplitude="2" frequency="7"/>
    <block id="sat" type="Saturation" lower="-1" upper="1"/>
    <block id="s" type="Sum" signs="+-"/>
    <block id="x" type="Integrator" x0="0" lower="-0.2" upper="0.3"/>
    <block id="d" type="UnitDelay" period="0.05" x0="0"/>
    <connect from="src.out" to="sat.in"/>
    <connect from="sat.out" to="s.in1"/>
    <connect from="d.out" to="s.in2"/>
    <connect from="s.out" to="x.in"/>
    <connect from="x.out" to="d.in"/>
    <log signal="x.out" name="x"/>
    <log signal="sat.out" name="sat"/>
    <log signal="s.out" name="s"/>
  </diagram>)";
  const tests::Run reuse = tests::run_text(xml);
  REQUIRE(reuse.result.completed);
  engine::RunSettings always = reuse.result.settings;
  always.reuse_root_outputs = false;
  engine::Simulation sim(reuse.compiled, always);
  const engine::RunResult computed = sim.run();
  REQUIRE(computed.completed);
  CHECK(reuse.result.stats.major_outputs_reused > 0);
  CHECK(reuse.result.stats.major_outputs_reused < reuse.result.stats.major_steps);  // hits
  CHECK(computed.stats.major_outputs_reused == 0);
  CHECK(computed.stats.major_steps == reuse.result.stats.major_steps);
  CHECK(computed.stats.zero_crossing_events == reuse.result.stats.zero_crossing_events);
  CHECK(computed.stats.zero_crossing_events > 0);
  REQUIRE(computed.log.data.size() == reuse.result.log.data.size());
  CHECK(std::memcmp(computed.log.data.data(), reuse.result.log.data.data(),
                    computed.log.data.size() * sizeof(double)) == 0);
}

TEST_CASE("an output row between major steps evaluates only what its logs need, to the same bits") {
  // x'' = mu (1 - x^2) x' - x plus an unlogged branch (a Gain of a Sine, a Fcn of it) and a
  // logged chain through feedthrough (Sine -> Gain -> Sum with x): output_step 0.01 is much
  // finer than CVODE's steps, so most rows are interpolated between major steps.
  const auto xml = [](const std::string& logs) {
    return R"(<diagram name="rows" t_end="5" solver="cvode-bdf" rtol="1e-6" atol="1e-9"
        output_step="0.01">
      <block id="x1" type="Integrator" x0="2"/>
      <block id="x2" type="Integrator" x0="0"/>
      <block id="f" type="Fcn" inputs="2" expr="(1-u1^2)*u2-u1"/>
      <block id="src" type="Sine" amplitude="1" frequency="3"/>
      <block id="g" type="Gain" k="2"/>
      <block id="s" type="Sum" signs="++"/>
      <block id="h" type="Fcn" inputs="1" expr="u1^3"/>
      <connect from="x2.out" to="x1.in"/>
      <connect from="x1.out" to="f.in1"/>
      <connect from="x2.out" to="f.in2"/>
      <connect from="f.out" to="x2.in"/>
      <connect from="src.out" to="g.in"/>
      <connect from="g.out" to="s.in1"/>
      <connect from="x1.out" to="s.in2"/>
      <connect from="src.out" to="h.in"/>)" +
           logs + "</diagram>";
  };
  const std::string some = R"(<log signal="x1.out" name="x"/><log signal="s.out" name="s"/>)";
  const tests::Run subset = tests::run_text(xml(some));
  const tests::Run all = tests::run_text(xml(some + R"(<log signal="x2.out" name="v"/>
      <log signal="f.out" name="f"/><log signal="src.out" name="src"/>
      <log signal="g.out" name="g"/><log signal="h.out" name="h"/>)"));
  REQUIRE(subset.result.completed);
  REQUIRE(all.result.completed);
  CHECK(subset.compiled->plan.rows_subset);
  CHECK(subset.compiled->plan.rows.size() < subset.compiled->plan.minor.size());
  CHECK_FALSE(all.compiled->plan.rows_subset);  // every output is logged
  CHECK(subset.result.stats.row_subset_evaluations > subset.result.stats.major_steps);
  CHECK(all.result.stats.row_subset_evaluations == 0);
  // Logging more changes nothing the solver sees: the same steps, and the logged columns of
  // the subset run equal the full run's bit for bit (s needs g and src through feedthrough; a
  // cone without them would log a stale value).
  CHECK(subset.result.stats.major_steps == all.result.stats.major_steps);
  for (const char* name : {"x", "s"}) {
    const Eigen::VectorXd a = subset.col(name), b = all.col(name);
    REQUIRE(a.size() == b.size());
    CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  }
}
