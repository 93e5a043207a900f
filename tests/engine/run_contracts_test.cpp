// Run contracts: the time grid is checked before anything runs (no wrapped tick
// product, no cast of a huge double), settings errors are located and print numbers in
// round-trip form, rows stream to a sink, and the engine contracts of update_major,
// Feedthrough and Simulation::derivatives.

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

#include "engine/compiling/compile.h"
#include "engine/model/eval.h"
#include "engine/output/output.h"
#include "engine/running/simulation.h"
#include "solvers/solver.h"
#include "tests/support/run_diagram.h"

namespace fs = std::filesystem;

namespace {

std::string diagram(const std::string& attrs, const std::string& body) {
  return "<diagram name=\"t\" " + attrs + ">\n" + body + "</diagram>\n";
}

const char* kDecay = R"(<block id="x" type="Integrator" x0="1"/>
  <block id="g" type="Gain" k="-1"/>
  <connect from="x.out" to="g.in"/>
  <connect from="g.out" to="x.in"/>
  <log signal="x.out" name="x"/>)";

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ---- item 1: the time grid -----------------------------------------------------------------

TEST_CASE("sample times whose common tick overflows int64 are a diagram error, not wrapped") {
  // 1/999999937 and 1/999999929 s (two primes near 1e9): lcm of the denominators ~1e18, times
  // the numerators overflows; std::lcm wrapped silently before the "too fine" check.
  const std::string text = diagram(
      "t_end=\"1e-6\" output_step=\"1e-7\" solver=\"rk4\" step=\"1e-7\"",
      R"(<block id="c" type="Constant" value="1"/>
         <block id="a" type="UnitDelay" period="1/999999937"/>
         <block id="b" type="UnitDelay" period="1/999999929"/>
         <connect from="c.out" to="a.in"/>
         <connect from="c.out" to="b.in"/>
         <log signal="a.out" name="a"/>)");
  const std::string msg = what_of([&] { tests::run_text(text); });
  CHECK(msg.find("not commensurate") != std::string::npos);
  CHECK(msg.find("test.xml:1") != std::string::npos);  // located at <diagram>
  CHECK_THROWS_AS(tests::run_text(text), engine::DiagramError);
}

TEST_CASE("t_end = 1e300 with a tiny output_step is refused before the run, naming the limit") {
  const std::string text =
      diagram("t_end=\"1e300\" output_step=\"1e-3\" solver=\"cvode-bdf\" rtol=\"1e-6\" "
              "atol=\"1e-8\"",
              kDecay);
  const std::string msg = what_of([&] { tests::run_text(text); });
  CHECK(msg.find("test.xml:1:") != std::string::npos);
  CHECK(msg.find("cannot be represented") != std::string::npos);
  CHECK(msg.find("t_end = 1e+300 s") != std::string::npos);
  CHECK(msg.find("t_end can be at most") != std::string::npos);
  CHECK_THROWS_AS(tests::run_text(text), engine::DiagramError);
  // Just below the limit the grid is fine (the run itself is not started here).
  const auto cd = tests::compile_text(text);
  engine::RunSettings s = engine::resolve_settings(cd->source->settings, {}, "test.xml");
  s.t_end = 3e15;  // 3e18 ticks of 1 ms: fits
  engine::Simulation sim(cd, s);
  CHECK(sim.time_grid().rows() == 3000000000000000001LL);
  s.t_end = 5e15;  // 5e18 ticks: does not
  engine::Simulation sim2(cd, s);
  CHECK_THROWS_AS(sim2.time_grid(), engine::DiagramError);
}

TEST_CASE("a grid whose output ticks overflow (out_time) is refused, not run") {
  // A fine rate makes the tick tiny, so a moderate t_end overflows k * out_ticks * num.
  const std::string text = diagram(
      "t_end=\"1e10\" output_step=\"1\" solver=\"cvode-bdf\" rtol=\"1e-6\" atol=\"1e-8\"",
      R"(<block id="c" type="Constant" value="1"/>
         <block id="a" type="UnitDelay" period="1/999999937"/>
         <connect from="c.out" to="a.in"/>
         <log signal="a.out" name="a"/>)");
  CHECK_THROWS_WITH_AS(tests::run_text(text), doctest::Contains("cannot be represented"),
                       engine::DiagramError);
}

TEST_CASE("common_tick still finds the exact rational tick of commensurate times") {
  const engine::Tick t = engine::common_tick({0.01, 0.05, 0.003}, "x");
  CHECK(t.num == 1);
  CHECK(t.den == 1000);
  CHECK(t.time(3000) == 3.0);
}

// ---- item 1 / 3: located, finite, positive settings ------------------------------------------

TEST_CASE("non-finite or non-positive settings are located errors with round-trip numbers") {
  struct Case {
    std::string attrs, expect;
  };
  const Case cases[] = {
      {"t_end=\"-0\" output_step=\"0.1\" solver=\"rk4\" step=\"0.1\"",
       "t_end must be finite and > 0, got -0 (attribute of <diagram>)"},
      {"t_end=\"1e308*10\" output_step=\"0.1\" solver=\"rk4\" step=\"0.1\"",
       "t_end must be finite and > 0, got inf"},
      {"t_end=\"1\" output_step=\"0\" solver=\"rk4\" step=\"0.1\"",
       "output_step must be finite and > 0, got 0"},
      {"t_end=\"1\" output_step=\"0.1\" solver=\"rk4\" step=\"-0.1\"",
       "step must be finite and > 0, got -0.1"},
      {"t_end=\"1\" output_step=\"0.1\" solver=\"cvode-bdf\" rtol=\"0\" atol=\"1e-8\"",
       "rtol must be finite and > 0, got 0"},
      {"t_end=\"1\" output_step=\"0.1\" solver=\"cvode-bdf\" rtol=\"1e-6\" atol=\"-1e-300\"",
       "atol must be finite and > 0, got -1e-300"},
      {"t_end=\"1\" output_step=\"0.1\" solver=\"cvode-bdf\" rtol=\"1e-6\" atol=\"1e-8\" "
       "max_step=\"-2\"",
       "max_step must be finite and >= 0, got -2"},
      {"t_end=\"1\" output_step=\"0.1\" solver=\"cvode-bdx\" rtol=\"1e-6\" atol=\"1e-8\"",
       "unknown solver 'cvode-bdx' (known: cvode-bdf, cvode-adams, rk4, euler)"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.attrs);
    const std::string text = "\n\n" + diagram(c.attrs, kDecay);  // <diagram> on line 3
    const std::string msg = what_of([&] { tests::run_text(text); });
    CHECK(msg.find(c.expect) != std::string::npos);
    CHECK(msg.find("test.xml:3:") != std::string::npos);
    CHECK(msg.find("0.000000") == std::string::npos);  // no std::to_string
  }
}

TEST_CASE("a bad command-line override names its flag") {
  const std::string text =
      diagram("t_end=\"1\" output_step=\"0.1\" solver=\"rk4\" step=\"0.1\"", kDecay);
  engine::SimSettings o;
  o.t_end = -0.5;
  CHECK_THROWS_WITH_AS(tests::run_text(text, o),
                       doctest::Contains("t_end must be finite and > 0, got -0.5 (from --t-end)"),
                       engine::DiagramError);
}

// ---- item 2: streaming and size checks -------------------------------------------------------

namespace {
struct Collect final : engine::RowSink {
  std::vector<std::vector<double>> rows;
  void write_row(std::span<const double> r) override { rows.emplace_back(r.begin(), r.end()); }
};
struct Failing final : engine::RowSink {
  int left = 3;
  void write_row(std::span<const double>) override {
    if (--left < 0) throw engine::OutputWriteError("cannot write 'x.csv.part': No space left");
  }
};
}  // namespace

TEST_CASE("rows stream to a sink, and without keep_log the log holds only columns and the count") {
  const std::string text =
      diagram("t_end=\"1\" output_step=\"0.1\" solver=\"rk4\" step=\"0.01\"", kDecay);
  const auto kept = tests::run_text(text);
  const auto cd = tests::compile_text(text);
  engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "test.xml"));
  Collect sink;
  sim.set_row_sink(&sink);
  sim.set_keep_log(false);
  const engine::RunResult r = sim.run();
  REQUIRE(r.completed);
  CHECK(r.log.rows() == 11);
  CHECK(r.log.data.empty());
  CHECK_FALSE(r.log.kept());
  CHECK(r.log.columns == std::vector<std::string>{"t", "x"});
  REQUIRE(sink.rows.size() == 11);
  for (long long k = 0; k < 11; ++k) {  // the streamed rows are the kept rows, bit for bit
    CHECK(sink.rows[k][0] == kept.result.log.at(k, 0));
    CHECK(sink.rows[k][1] == kept.result.log.at(k, 1));
  }
}

TEST_CASE("a sink's write failure ends the run incomplete, blaming no block") {
  const std::string text =
      diagram("t_end=\"1\" output_step=\"0.1\" solver=\"rk4\" step=\"0.01\"", kDecay);
  const auto cd = tests::compile_text(text);
  engine::Simulation sim(cd, engine::resolve_settings(cd->source->settings, {}, "test.xml"));
  Failing sink;
  sim.set_row_sink(&sink);
  const engine::RunResult r = sim.run();
  CHECK_FALSE(r.completed);
  REQUIRE(r.error);
  CHECK(std::string(r.error->what()).find("No space left") != std::string::npos);
  CHECK(r.error->info().block.empty());
}

TEST_CASE("a kept log larger than the machine's memory is refused before the run") {
  // 1e12 rows x 2 columns x 8 bytes = 16 TB.
  const std::string text = diagram(
      "t_end=\"1e9\" output_step=\"1e-3\" solver=\"cvode-bdf\" rtol=\"1e-6\" atol=\"1e-8\"",
      kDecay);
  CHECK_THROWS_WITH_AS(tests::run_text(text),
                       doctest::Contains("in-memory log of this run would take 16000000000016 "
                                         "bytes (1000000000001 rows x 2 columns x 8 bytes)"),
                       engine::DiagramError);
}

TEST_CASE("CsvStream writes header and rows, commits atomically, and refuses a too large file") {
  const fs::path dir =
      fs::temp_directory_path() / ("blocksim_csvstream_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "r.csv").string();
  std::string part;
  {
    engine::CsvStream s(path, {"t", "x"}, 2, {"test.xml", 1, 0});
    s.write_row(std::vector<double>{0.0, 0.1});
    s.write_row(std::vector<double>{0.5, -0.0});
    CHECK(s.part().rfind(path + ".", 0) == 0);  // <path>.<pid>-<n>.part
    CHECK(s.part().size() > 5);
    CHECK(s.part().compare(s.part().size() - 5, 5, ".part") == 0);
    CHECK(fs::exists(s.part()));
    CHECK_FALSE(fs::exists(path));
    part = s.part();
    s.commit();
  }
  CHECK_FALSE(fs::exists(part));
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  CHECK(ss.str() == "t,x\n0,0.1\n0.5,-0\n");
  {  // destroyed without commit (an exception before the run ended): no file left
    engine::CsvStream s((dir / "q.csv").string(), {"t"}, 1, {"test.xml", 1, 0});
    s.write_row(std::vector<double>{1.0});
    part = s.part();
  }
  CHECK_FALSE(fs::exists(part));
  CHECK_FALSE(fs::exists(dir / "q.csv"));
  // 1e18 rows do not fit on any disk: both sizes are named.
  const std::string msg = what_of([&] {
    engine::CsvStream s((dir / "big.csv").string(), {"t", "x"}, 1000000000000000000LL,
                        {"test.xml", 4, 0});
  });
  CHECK(msg.find("test.xml:4: the CSV of this run may take up to 5e+19 bytes") !=
        std::string::npos);
  CHECK(msg.find("bytes free in") != std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))  // no temporary file of any name is left
    CHECK(e.path().extension() != ".part");
  fs::remove_all(dir);
}

TEST_CASE("csv_text reserves enough for the longest values (no regrowth)") {
  engine::Log log;
  log.columns = {"t", "x"};
  for (int k = 0; k < 100; ++k) {
    log.data.push_back(-2.2250738585072014e-308);
    log.data.push_back(-1.2345678901234567e-300);
  }
  const std::string s = engine::csv_text(log);
  CHECK(s.capacity() >= s.size());
  CHECK(s.size() > 100 * 2 * 20);  // the values really are long
  CHECK(s.size() <= 4 + 100 * 2 * engine::kCsvBytesPerValue);
}

// ---- item 3: DOT escaping --------------------------------------------------------------------

namespace {
/// Minimal DOT string-literal check: every '"' that is not escaped opens or closes a string,
/// nothing but an escape follows a backslash inside one, and no raw newline is inside one.
bool dot_strings_balanced(const std::string& dot) {
  bool in = false;
  for (std::size_t i = 0; i < dot.size(); ++i) {
    const char c = dot[i];
    if (in && c == '\\') {
      if (i + 1 >= dot.size()) return false;
      ++i;
      continue;
    }
    if (in && c == '\n') return false;
    if (c == '"') in = !in;
  }
  return !in;
}
}  // namespace

TEST_CASE("dot_escape makes any id a valid DOT string") {
  CHECK(engine::dot_escape("a\"b") == "a\\\"b");
  CHECK(engine::dot_escape("a\\b") == "a\\\\b");
  CHECK(engine::dot_escape("a\nb") == "a\\nb");
  for (const std::string id : {"q\"", "back\\", "new\nline", "\"\\\"\\", "plain"}) {
    CAPTURE(id);
    const std::string lit = "\"" + engine::dot_escape(id) + "\"";
    CHECK(dot_strings_balanced(lit));
  }
  // The whole graph of a diagram whose name and ids need escaping.
  engine::Diagram d("n\"ame\\");
  auto cd_text = diagram("t_end=\"1\" output_step=\"0.1\" solver=\"rk4\" step=\"0.1\"",
                         R"(<block id="a&quot;b\" type="Constant" value="1"/>
                            <block id="g" type="Gain" k="2"/>
                            <connect from="a&quot;b\.out" to="g.in"/>)");
  const auto cd = tests::compile_text(cd_text);
  const std::string dot = cd->to_dot();
  CHECK(dot.find("a\\\"b\\\\") != std::string::npos);
  CHECK(dot_strings_balanced(dot));
}

// ---- item 4: engine contracts ----------------------------------------------------------------

namespace {

/// A block with only a discrete state that counts major steps through update_major (it
/// overrides nothing else that runs at major steps): before the fix it was never called.
class MajorCounter final : public engine::Block {
 public:
  explicit MajorCounter(std::string id) : Block(std::move(id), "MajorCounter") {
    out_ = declare_output("out", engine::Shape::scalar(), &MajorCounter::calc,
                          engine::kNoFeedthrough);
    n_ = declare_discrete_state("n", Eigen::VectorXd::Zero(1));
    set_sample_time(engine::SampleTime::discrete(1.0));
  }
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override {
    m.reset_discrete(n_, 0, ev.discrete_state(n_)[0] + 1.0);
    return false;
  }

 private:
  void calc(const engine::Eval& ev, engine::VectorRef y) const { y[0] = ev.discrete_state(n_)[0]; }
  engine::OutputPort out_;
  engine::DiscreteSlot n_;
};

/// x' = 1/x: infinite at x = 0.
class Reciprocal final : public engine::Block {
 public:
  explicit Reciprocal(std::string id) : Block(std::move(id), "Reciprocal") {
    x_ = declare_state("x", Eigen::VectorXd::Ones(1));
    declare_output("out", engine::Shape::scalar(), &Reciprocal::calc, engine::kNoFeedthrough);
  }
  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override {
    xdot[0] = 1.0 / ev.state(x_)[0];
  }

 private:
  void calc(const engine::Eval& ev, engine::VectorRef y) const { y = ev.state(x_); }
  engine::StateSlot x_;
};

}  // namespace

TEST_CASE("update_major is called for a block with only a discrete state") {
  auto d = std::make_shared<engine::Diagram>("t");
  d->add(std::make_unique<MajorCounter>("c"));
  d->log("c.out", "n");
  const auto cd = engine::compile(d);
  engine::RunSettings s;
  s.t_end = 3.0;
  s.output_step = 1.0;
  s.solver.method = "rk4";
  s.solver.fixed_step = 1.0;
  engine::Simulation sim(cd, s);
  const auto r = sim.run();
  REQUIRE(r.completed);
  // Major steps at t = 0, 1, 2, 3; each call adds one. The logged value at t = k is the count
  // after the update_major calls up to and including t = k (outputs are recomputed at hits).
  CHECK(r.stats.major_steps >= 4);
  CHECK(sim.final_value("c.out")[0] > 0.0);
  CHECK(r.log.at(3, 1) >= 3.0);
}

TEST_CASE("Feedthrough has no default-constructed meaning") {
  static_assert(!std::is_default_constructible_v<engine::Feedthrough>);
  CHECK(engine::Feedthrough::all().is_all());
  CHECK_FALSE(engine::Feedthrough::none().is_all());
  CHECK(engine::Feedthrough::none().ports().empty());
  CHECK_FALSE(engine::Feedthrough({engine::InputPort{0}}).is_all());
}

TEST_CASE("Simulation::derivatives reports a non-finite derivative, naming block and state") {
  auto d = std::make_shared<engine::Diagram>("t");
  d->add(std::make_unique<Reciprocal>("r"));
  const auto cd = engine::compile(d);
  engine::RunSettings s;
  s.t_end = 1.0;
  s.output_step = 0.5;
  s.solver.method = "rk4";
  s.solver.fixed_step = 0.5;
  engine::Simulation sim(cd, s);
  std::vector<double> x{2.0}, xdot{0.0};
  sim.derivatives(0.0, x, xdot);
  CHECK(xdot[0] == 0.5);
  x[0] = 0.0;
  const std::string msg = what_of([&] { sim.derivatives(0.0, x, xdot); });
  CHECK(msg.find("'r' (Reciprocal)") != std::string::npos);
  CHECK(msg.find("derivative of state 'r.x") != std::string::npos);
  CHECK(msg.find("infinite") != std::string::npos);
  CHECK_THROWS_AS(sim.derivatives(0.0, x, xdot), engine::SimulationError);
  x[0] = 4.0;  // recovers: the failure is not sticky
  sim.derivatives(0.0, x, xdot);
  CHECK(xdot[0] == 0.25);
}

TEST_CASE("one solver table: names, kinds, and the settings each kind needs") {
  const auto table = solvers::solver_table();
  REQUIRE(table.size() == 4);
  CHECK(solvers::find_solver("cvode-bdf")->adaptive());
  CHECK(solvers::find_solver("cvode-adams")->adaptive());
  CHECK(solvers::find_solver("rk4")->fixed_step());
  CHECK(solvers::find_solver("euler")->fixed_step());
  CHECK(solvers::find_solver("cvode") == nullptr);
  for (const auto& s : table) {  // every entry can be built
    CAPTURE(s.name);
    solvers::SolverSettings ss;
    ss.method = s.name;
    ss.rtol = 1e-6;
    ss.atol = 1e-8;
    ss.fixed_step = 0.1;
    CHECK(solvers::make_solver(ss) != nullptr);
    CHECK_FALSE(std::string(s.description).empty());
  }
}
