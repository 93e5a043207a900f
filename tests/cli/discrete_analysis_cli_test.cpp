// The analysis commands on discrete diagrams, through the built binary:
//   - `blocksim bode` of a UnitDelay/DiscreteTransferFcn loop (tests/data/linearize/
//     discrete_loop.xml) and of a continuous plant under a zero-order hold and a discrete PI
//     controller (tests/data/bode/sampled_pi.xml): the CSV against their transfer functions in
//     z (reference values printed by discrete_analysis_reference.py beside this file, from the
//     hand-written transfer functions in 50-digit arithmetic, checked against
//     scipy.signal.dfreqresp where scipy is installed), and the default grid, which ends at the
//     Nyquist frequency pi/h;
//   - `blocksim poles` of a stable and an unstable discrete loop: |z| and the stability line;
//   - `blocksim bode --loop` margins of L(z) = K h / (z (z - 1)) (tests/data/bode/dloop.xml)
//     against their closed forms (derived below);
//   - `blocksim linearize --sample-time H`: the JSON's sample_time and discrete state names,
//     and the zero-order-hold model of a continuous diagram at H;
//   - `blocksim linearize` at a Saturation's limit and a Switch's threshold: the warning names
//     each block and the side taken, and the matrices are those of that side.
//
// Tolerances. The frequency responses: 1e-10 relative, as for the linearization of linear
// diagrams (tests/engine/linearize_linear_test.cpp): the discrete models are composed from the
// blocks' exact Jacobians and the plant's matrix exponential, accurate to a few ulps, and the
// response at z = exp(j w h) of these low-order, well-separated loops loses at most a few more
// digits; the CSV holds shortest round-trip decimals. The margins are refined by a root search
// to a few ulps of w: 1e-9 relative.

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "report/json_read.h"
#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

using cd = std::complex<double>;
constexpr double kRespTol = 1e-10;
constexpr double kMarginTol = 1e-9;
constexpr double kH = 0.1;  // the sample time of every diagram here

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

std::string data(const std::string& rel) { return tests::source_path("tests/data/" + rel); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_discrete_cli_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

bool rel_close(double a, double b, double rel) {
  return std::abs(a - b) <= rel * std::max(std::abs(b), 1.0);
}

std::vector<std::vector<double>> csv_rows(const fs::path& p, std::vector<std::string>& header) {
  std::istringstream in(tests::read_file(p));
  std::string line;
  std::vector<std::vector<double>> rows;
  bool first = true;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (first) {
      header = cells;
      first = false;
      continue;
    }
    std::vector<double> row;
    for (const auto& s : cells) row.push_back(std::stod(s));
    rows.push_back(row);
  }
  return rows;
}

// The complex response a CSV row states: |H| from its dB, arg H from its phase.
cd response_of(double mag_db, double phase_deg) {
  return std::polar(std::pow(10.0, mag_db / 20.0), phase_deg * std::numbers::pi / 180.0);
}

cd polyval(const std::vector<double>& c, cd z) {
  cd v = 0.0;
  for (double x : c) v = v * z + x;
  return v;
}

// The hand transfer functions (see each diagram's comment).
cd discrete_loop_tf(cd z) {
  return polyval({0.5, 0.2, 0.0}, z) / polyval({1.0, -0.6, 0.6, 0.2}, z);
}
cd sampled_pi_tf(cd z) {
  const double a = std::exp(-kH);
  const cd cp = (1.0 - a) * (0.8 * z - 0.6);
  return cp / ((z - 1.0) * (z - a) + cp);
}

// discrete_analysis_reference.py's output on --w -1:1.4:5: re0 im0 re1 im1 ...
const std::vector<double> kDiscreteLoopRef = {
    0.5833833371530535,  -0.001666902804655552, 0.5841267404293534,  -0.006650044032223889,
    0.596138199985199,   -0.027382450927336228, 0.8661646171747219,  -0.2090172001475744,
    -0.18941897870802865, 0.02025246857512466};
const std::vector<double> kSampledPiRef = {
    1.0009831966598788,  -0.05032209083811569, 1.01031825430281,    -0.21914358085904212,
    0.22722143243884899, -0.860795965859303,   -0.05833632770145021, -0.1155917704266792,
    -0.03650767513725621, -0.011107203378478946};

void check_against_reference(const fs::path& csv, const std::string& tag,
                             const std::vector<double>& ref, cd (*tf)(cd)) {
  std::vector<std::string> header;
  const auto rows = csv_rows(csv, header);
  REQUIRE(header == std::vector<std::string>{"w", "mag_db[" + tag + "]", "phase_deg[" + tag + "]"});
  REQUIRE(rows.size() == 5);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CAPTURE(k);
    const double w = rows[k][0];
    CHECK(rel_close(w, std::pow(10.0, -1.0 + 0.6 * k), 1e-14));
    const cd got = response_of(rows[k][1], rows[k][2]);
    const cd want(ref[2 * k], ref[2 * k + 1]);
    CHECK(std::abs(got - want) <= kRespTol * std::abs(want));
    // The hand transfer function in double precision, at the CSV's own w.
    const cd hand = tf(std::exp(cd(0.0, w * kH)));
    CHECK(std::abs(got - hand) <= kRespTol * std::abs(hand));
  }
}

}  // namespace

TEST_CASE("blocksim bode on a UnitDelay/DiscreteTransferFcn loop: the response at z = exp(jwh)") {
  const fs::path dir = fresh_dir("dloop_bode");
  const auto r = blocksim("bode " + data("linearize/discrete_loop.xml") +
                          " --input r.out --output dtf.out --w -1:1.4:5 --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  check_against_reference(dir / "discrete_loop.bode.csv", "dtf.out<-r.out", kDiscreteLoopRef,
                          discrete_loop_tf);
  CHECK(fs::file_size(dir / "discrete_loop.bode.png") > 1000);
  fs::remove_all(dir);
}

TEST_CASE("blocksim bode on a discrete loop: the default grid ends at the Nyquist frequency pi/h") {
  const fs::path dir = fresh_dir("dloop_grid");
  const auto r = blocksim("bode " + data("linearize/discrete_loop.xml") +
                          " --input r.out --output dtf.out --out " + dir.string() + " --quiet");
  INFO(r.out);
  REQUIRE(r.status == 0);
  std::vector<std::string> header;
  const auto rows = csv_rows(dir / "discrete_loop.bode.csv", header);
  REQUIRE(rows.size() == 400);
  CHECK(rel_close(rows.back()[0], std::numbers::pi / kH, 1e-15));
  for (std::size_t k = 1; k < rows.size(); ++k) CHECK(rows[k][0] > rows[k - 1][0]);
  for (const auto& row : rows) {
    CAPTURE(row[0]);
    const cd hand = discrete_loop_tf(std::exp(cd(0.0, row[0] * kH)));
    CHECK(std::abs(response_of(row[1], row[2]) - hand) <= kRespTol * std::abs(hand));
  }
  // A grid above pi/h is refused, the limit named.
  const auto bad = blocksim("bode " + data("linearize/discrete_loop.xml") +
                            " --input r.out --output dtf.out --w -1:2:5 --out " + dir.string());
  CHECK(bad.status == 1);
  CHECK(bad.out.find("above the Nyquist frequency pi/h = 31.4159 rad/s") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("blocksim bode on a continuous plant under a zero-order hold and a discrete PI controller") {
  const fs::path dir = fresh_dir("sampled_pi");
  const std::string cmd = "bode " + data("bode/sampled_pi.xml") +
                          " --input r.out --output plant.out --w -1:1.4:5 --quiet --out ";
  auto r = blocksim(cmd + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  check_against_reference(dir / "sampled_pi.bode.csv", "plant.out<-r.out", kSampledPiRef,
                          sampled_pi_tf);
  // --sample-time 0.1 is the default (the smallest period): the same file.
  const std::string first = tests::read_file(dir / "sampled_pi.bode.csv");
  r = blocksim(cmd + dir.string() + " --sample-time 0.1");
  REQUIRE(r.status == 0);
  CHECK(tests::read_file(dir / "sampled_pi.bode.csv") == first);
  fs::remove_all(dir);
}

// dloop.xml: L(z) = K h / (z (z - 1)), h = 0.1. On the unit circle z = e^{jθ}, θ = w h:
//   z - 1 = e^{jθ/2} 2j sin(θ/2), so L = K h e^{-j 3θ/2} / (2j sin(θ/2)):
//   |L| = K h / (2 sin(θ/2)),  arg L = -90 deg - 3θ/2.
// Phase crossover: -90 - 3θ/2 = -180 deg  =>  θ = π/3, w = π/(3h); there sin(θ/2) = 1/2, |L| = K h:
//   GM = 1/(K h).
// Gain crossover: |L| = 1  =>  sin(θ/2) = K h/2, θ = 2 asin(K h/2), w = θ/h;
//   PM = 180 + arg L = 90 deg - 3 asin(K h/2).
// Closed loop: z^2 - z + K h = 0; for K h > 1/4 a complex pair with |z|^2 = K h: stable iff
// K h < 1, as GM = 1/(K h) > 1 says.
TEST_CASE("blocksim bode --loop on a discrete loop: margins of K h/(z(z-1)) against their closed forms") {
  for (const double K : {2.0, 5.0}) {
    CAPTURE(K);
    const std::string k = K == 2.0 ? "2" : "5";
    const fs::path dir = fresh_dir("dloop_margins");
    const auto r = blocksim("bode " + data("bode/dloop.xml") + " --loop e.out --set K=" + k +
                            " --out " + dir.string());
    INFO(r.out);
    REQUIRE(r.status == 0);
    const report::Json j =
        report::parse_json(tests::read_file(dir / ("dloop__K=" + k + ".margins.json")));
    const double kh = K * kH;
    CHECK(rel_close(j.get("sample_time")->number, kH, 1e-15));
    CHECK(rel_close(j.get("phase_crossover")->number, std::numbers::pi / (3 * kH), kMarginTol));
    CHECK(rel_close(j.get("gain_margin")->number, 1.0 / kh, kMarginTol));
    CHECK(rel_close(j.get("gain_crossover")->number, 2 * std::asin(kh / 2) / kH, kMarginTol));
    CHECK(rel_close(j.get("phase_margin_deg")->number,
                    90.0 - 3 * std::asin(kh / 2) * 180 / std::numbers::pi, kMarginTol));
    const report::Json& poles = *j.get("closed_loop_poles");
    REQUIRE(poles.array.size() == 2);
    for (const report::Json& p : poles.array) {
      const cd z(p.get("re")->number, p.get("im")->number);
      CHECK(std::abs(z * z - z + kh) < kMarginTol);
      CHECK(rel_close(p.get("magnitude")->number, std::abs(z), 1e-12));
    }
    CHECK(j.get("closed_loop_stable")->boolean);
    CHECK(r.out.find("loop at e.out (L = -return/injection, negative feedback), discrete, h = 0.1 s") !=
          std::string::npos);
    fs::remove_all(dir);
  }
}

TEST_CASE("blocksim poles on discrete loops: |z| printed, inside or outside the unit circle") {
  const fs::path dir = fresh_dir("dloop_poles");
  // K = 2: z^2 - z + 0.2 = 0, z = (1 +- sqrt(0.2))/2, real, inside the unit circle.
  auto r = blocksim("poles " + data("bode/dloop.xml") + " --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("2 poles at t = 0 s (discrete, h = 0.1 s; damping and wn of log(z)/h):") !=
        std::string::npos);
  CHECK(r.out.find("|z|") != std::string::npos);
  CHECK(r.out.find("0.723607") != std::string::npos);  // (1 + sqrt(0.2))/2, %.6g
  CHECK(r.out.find("0.276393") != std::string::npos);
  CHECK(r.out.find("stable: every pole inside the unit circle") != std::string::npos);
  report::Json j = report::parse_json(tests::read_file(dir / "dloop.poles.json"));
  CHECK(j.get("stable")->boolean);
  CHECK(rel_close(j.get("sample_time")->number, kH, 1e-15));
  for (const report::Json& p : j.get("poles")->array) {
    const cd z(p.get("re")->number, p.get("im")->number);
    CHECK(std::abs(z * z - z + 0.2) < kMarginTol);
    CHECK(rel_close(p.get("magnitude")->number, std::abs(z), 1e-12));
    // wn = |log(z)|/h of a real z in (0, 1): -log(z)/h, damping 1.
    CHECK(rel_close(p.get("natural_frequency")->number, -std::log(z.real()) / kH, kMarginTol));
    CHECK(rel_close(p.get("damping")->number, 1.0, kMarginTol));
  }
  // K = 20: z^2 - z + 2 = 0, z = 1/2 +- j sqrt(7)/2, |z| = sqrt(2): outside.
  r = blocksim("poles " + data("bode/dloop.xml") + " --set K=20 --out " + dir.string());
  REQUIRE(r.status == 0);
  CHECK(r.out.find("not asymptotically stable: 2 poles on or outside the unit circle") !=
        std::string::npos);
  CHECK(r.out.find("1.41421") != std::string::npos);
  j = report::parse_json(tests::read_file(dir / "dloop__K=20.poles.json"));
  CHECK_FALSE(j.get("stable")->boolean);
  for (const report::Json& p : j.get("poles")->array) {
    CHECK(rel_close(p.get("re")->number, 0.5, kMarginTol));
    CHECK(rel_close(std::abs(p.get("im")->number), std::sqrt(7.0) / 2, kMarginTol));
    CHECK(rel_close(p.get("magnitude")->number, std::sqrt(2.0), kMarginTol));
  }
  fs::remove_all(dir);
}

// L(z) = K h/(z(z - 1)) has poles at z = 0 (wn infinite) and z = 1, which L = 1/T - 1 gives as
// a rounding residue (wn ~1e-15 rad/s): the default grid must not start there but at a decade
// below the Nyquist frequency, as for a model without poles off those two.
TEST_CASE("blocksim bode --loop on a discrete integrator loop: the default grid spans 0.1 to pi/h") {
  const fs::path dir = fresh_dir("dloop_loop_grid");
  const auto r = blocksim("bode " + data("bode/dloop.xml") + " --loop e.out --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("(400 frequencies, 0.1 to 31.4159 rad/s)") != std::string::npos);
  std::vector<std::string> header;
  const auto rows = csv_rows(dir / "dloop.bode.csv", header);
  REQUIRE(rows.size() == 400);
  CHECK(rel_close(rows.front()[0], 0.1, 1e-15));
  CHECK(rel_close(rows.back()[0], std::numbers::pi / kH, 1e-15));
  // Every point is L(e^{jwh}) = 0.2 / (z (z - 1)).
  for (const auto& row : rows) {
    CAPTURE(row[0]);
    const cd z = std::exp(cd(0.0, row[0] * kH)), L = 0.2 / (z * (z - 1.0));
    CHECK(std::abs(response_of(row[1], row[2]) - L) <= kRespTol * std::abs(L));
  }
  fs::remove_all(dir);
}

namespace {

double at(const report::Json& m, std::size_t i, std::size_t j) {
  REQUIRE(i < m.array.size());
  REQUIRE(j < m.array[i].array.size());
  return m.array[i].array[j].number;
}

std::vector<std::string> names(const report::Json& j) {
  std::vector<std::string> out;
  for (const report::Json& e : j.array) out.push_back(e.string);
  return out;
}

}  // namespace

// Characteristic polynomial and first Markov parameter: numbers of the model whatever the
// realisation of each block. Tolerance 1e-12: the model is composed exactly (a few roundings
// of products and of the plant's matrix exponential).
TEST_CASE("blocksim linearize --sample-time H: a discrete model at H, its discrete states named") {
  const fs::path dir = fresh_dir("lin_h");
  for (const std::string h_opt : {" --sample-time 0.1", ""}) {  // the default is the period
    CAPTURE(h_opt);
    fs::remove_all(dir);
    const auto r = blocksim("linearize " + data("bode/sampled_pi.xml") +
                            " --input r.out --output plant.out --quiet --out " + dir.string() + h_opt);
    INFO(r.out);
    REQUIRE(r.status == 0);
    const report::Json j = report::parse_json(tests::read_file(dir / "sampled_pi.linear.json"));
    CHECK(j.get("sample_time")->number == 0.1);
    CHECK(names(*j.get("states")) == std::vector<std::string>{"plant.x", "c.x"});
    // (z - 1)(z - a) + (1 - a)(0.8 z - 0.6) = z^2 - tr z + det.
    const double a = std::exp(-kH);
    const report::Json& A = *j.get("A");
    CHECK(rel_close(at(A, 0, 0) + at(A, 1, 1), (1 + a) - 0.8 * (1 - a), 1e-12));
    CHECK(rel_close(at(A, 0, 0) * at(A, 1, 1) - at(A, 0, 1) * at(A, 1, 0), a - 0.6 * (1 - a), 1e-12));
    // C B: the leading numerator coefficient (1 - a) 0.8 (D = 0: the plant does not feed through).
    const report::Json &B = *j.get("B"), &C = *j.get("C");
    CHECK(rel_close(at(C, 0, 0) * at(B, 0, 0) + at(C, 0, 1) * at(B, 1, 0), 0.8 * (1 - a), 1e-12));
    CHECK(at(*j.get("D"), 0, 0) == 0.0);
  }
  fs::remove_all(dir);
}

// mass_spring.xml is continuous: A has s^2 + 0.25 s + 2 (sigma = -0.125, wd = sqrt(2 - 1/64)).
// At --sample-time H its zero-order-hold model has Ad = exp(A H): trace 2 e^{sigma H} cos(wd H),
// determinant e^{2 sigma H}.
TEST_CASE("blocksim linearize --sample-time H on a continuous diagram: its zero-order-hold model") {
  const fs::path dir = fresh_dir("lin_zoh");
  const auto r = blocksim("linearize " + data("linearize/mass_spring.xml") +
                          " --input f.out --output x.out --sample-time 0.25 --quiet --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const report::Json j = report::parse_json(tests::read_file(dir / "mass_spring.linear.json"));
  CHECK(j.get("sample_time")->number == 0.25);
  CHECK(j.get("states")->array.size() == 2);
  const double H = 0.25, sigma = -0.125, wd = std::sqrt(2.0 - 1.0 / 64);
  const report::Json& A = *j.get("A");
  CHECK(rel_close(at(A, 0, 0) + at(A, 1, 1), 2 * std::exp(sigma * H) * std::cos(wd * H), 1e-12));
  CHECK(rel_close(at(A, 0, 0) * at(A, 1, 1) - at(A, 0, 1) * at(A, 1, 0), std::exp(2 * sigma * H), 1e-12));
  fs::remove_all(dir);
}

// dint.xml: L(z) = K h/(z - 1), h = 0.1. On the unit circle, L = K h e^{-jθ/2}/(2j sin(θ/2)):
//   |L| = K h/(2 sin(θ/2)), arg L = -90 deg - θ/2.
// Phase crossover at θ = π only, the Nyquist frequency w = π/h (the end of the grid), where
// |L| = K h/2: GM = 2/(K h). Gain crossover: sin(θ/2) = K h/2, w = 2 asin(K h/2)/h,
// PM = 90 deg - asin(K h/2). Closed loop: z = 1 - K h.
TEST_CASE("blocksim bode --loop on a discrete integrator: the phase crossover at pi/h is found") {
  const fs::path dir = fresh_dir("dint_margins");
  const auto r = blocksim("bode " + data("bode/dint.xml") + " --loop e.out --set K=5 --out " +
                          dir.string() + " --quiet");
  INFO(r.out);
  REQUIRE(r.status == 0);
  const report::Json j = report::parse_json(tests::read_file(dir / "dint__K=5.margins.json"));
  const double kh = 0.5;
  CHECK(rel_close(j.get("phase_crossover")->number, std::numbers::pi / kH, kMarginTol));
  CHECK(rel_close(j.get("gain_margin")->number, 2.0 / kh, kMarginTol));
  CHECK(rel_close(j.get("gain_crossover")->number, 2 * std::asin(kh / 2) / kH, kMarginTol));
  CHECK(rel_close(j.get("phase_margin_deg")->number,
                  90.0 - std::asin(kh / 2) * 180 / std::numbers::pi, kMarginTol));
  REQUIRE(j.get("closed_loop_poles")->array.size() == 1);
  CHECK(rel_close(j.get("closed_loop_poles")->array[0].get("re")->number, 1.0 - kh, kMarginTol));
  CHECK(j.get("closed_loop_stable")->boolean);
  fs::remove_all(dir);
}

// A second-order DiscreteTransferFcn and a UnitDelay: one name per discrete state, in block
// order, the vector state indexed from 1. Its characteristic polynomial is T's denominator
// z^3 - 0.6 z^2 + 0.6 z + 0.2 (discrete_loop.xml): trace 0.6, determinant -0.2.
TEST_CASE("blocksim linearize --sample-time H: the discrete states of a loop, each named") {
  const fs::path dir = fresh_dir("lin_names");
  const auto r = blocksim("linearize " + data("linearize/discrete_loop.xml") +
                          " --input r.out --output dtf.out --sample-time 0.1 --quiet --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const report::Json j = report::parse_json(tests::read_file(dir / "discrete_loop.linear.json"));
  CHECK(j.get("sample_time")->number == 0.1);
  CHECK(names(*j.get("states")) == std::vector<std::string>{"dtf.x[1]", "dtf.x[2]", "d.x"});
  const report::Json& A = *j.get("A");
  REQUIRE(A.array.size() == 3);
  CHECK(rel_close(at(A, 0, 0) + at(A, 1, 1) + at(A, 2, 2), 0.6, 1e-12));
  const auto m = [&](int i, int k) { return at(A, static_cast<std::size_t>(i), static_cast<std::size_t>(k)); };
  const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                     m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                     m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  CHECK(rel_close(det, -0.2, 1e-12));
  fs::remove_all(dir);
}
