// `blocksim bode` and `blocksim poles` through the built binary, and `blocksim linearize
// --format mat`:
//   - the margins of L(s) = K/(s(s+1)(s+2)) (tests/data/bode/loop3.xml) against their closed
//     forms: phase crossover sqrt(2), GM = 6/K; gain crossover w_gc from the cubic
//     x^3 + 5x^2 + 4x - K^2 = 0 (x = w^2), PM = 90 - atan(w_gc) - atan(w_gc/2) deg; the closed-
//     loop poles are the roots of s^3 + 3s^2 + 2s + K;
//   - the --loop formula L = 1/T - 1 on the same loop: the CSV's magnitude and phase of L
//     against K/(jw(jw+1)(jw+2)) at every frequency, opened at e.out and at g.out;
//   - a MIMO response (tests/data/linearize/mass_spring.xml, x'' = (f - 0.5 x' - k x)/2) on
//     --w -1:1:5 against 1/(2s^2 + 0.5s + k) and s^2/(2s^2 + 0.5s + k);
//   - poles of the mass-spring and their damping and natural frequency;
//   - linearize --format mat|both writing the .linear.mat (read back in Python).
//
// Tolerances: these are linear diagrams; the linearization is exact up to the rounding of
// central differences (~1e-10 relative in A, B, C, D), the margins are refined by a root search
// to a few ulps of w, and the files hold shortest round-trip decimals. 1e-8 relative bounds the
// first with a margin of 100 and says nothing looser than the linearization promises.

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
constexpr double kTol = 1e-8;

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

std::string loop3() { return tests::source_path("tests/data/bode/loop3.xml"); }
std::string mass_spring() { return tests::source_path("tests/data/linearize/mass_spring.xml"); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("blocksim_bode_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

bool rel_close(double a, double b, double rel) { return std::abs(a - b) <= rel * std::max(std::abs(b), 1.0); }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    FAIL("no column " << name);
    return -1;
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::istringstream in(tests::read_file(p));
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (first) {
      c.header = cells;
      first = false;
      continue;
    }
    std::vector<double> row;
    for (const auto& s : cells) row.push_back(std::stod(s));
    c.rows.push_back(row);
  }
  return c;
}

// The positive root x of x^3 + a x^2 + b x + c = 0 with three real roots (trigonometric form of
// Cardano's formula), or the single real root.
double cubic_positive_root(double a, double b, double c) {
  const double p = b - a * a / 3, q = 2 * a * a * a / 27 - a * b / 3 + c;
  const double disc = q * q / 4 + p * p * p / 27;
  std::vector<double> roots;
  if (disc < 0) {
    const double r = 2 * std::sqrt(-p / 3), phi = std::acos(3 * q / (2 * p) * std::sqrt(-3 / p));
    for (int k = 0; k < 3; ++k) roots.push_back(r * std::cos(phi / 3 - 2 * std::numbers::pi * k / 3) - a / 3);
  } else {
    roots.push_back(std::cbrt(-q / 2 + std::sqrt(disc)) + std::cbrt(-q / 2 - std::sqrt(disc)) - a / 3);
  }
  double best = -1;
  for (double x : roots)
    if (x > 0) best = x;
  return best;
}

cd loop_tf(double K, double w) {
  const cd s(0.0, w);
  return K / (s * (s + 1.0) * (s + 2.0));
}

}  // namespace

TEST_CASE("blocksim bode --loop: margins of K/(s(s+1)(s+2)) against their closed forms") {
  for (const double K : {2.0, 0.5}) {
    CAPTURE(K);
    const fs::path dir = fresh_dir("margins");
    const std::string k = K == 2.0 ? "2" : "0.5";
    const auto r = blocksim("bode " + loop3() + " --loop e.out --set K=" + k + " --out " + dir.string());
    INFO(r.out);
    REQUIRE(r.status == 0);
    const fs::path file = dir / ("loop3__K=" + k + ".margins.json");
    REQUIRE(fs::exists(file));
    const report::Json j = report::parse_json(tests::read_file(file));
    // Phase crossover: Im L(jw) = 0 at w^2 = 2, where |L| = K/6.
    CHECK(rel_close(j.get("phase_crossover")->number, std::sqrt(2.0), kTol));
    CHECK(rel_close(j.get("gain_margin")->number, 6.0 / K, kTol));
    CHECK(rel_close(j.get("gain_margin_db")->number, 20 * std::log10(6.0 / K), kTol));
    // Gain crossover: |L(jw)| = 1 <=> w^2 (w^2 + 1)(w^2 + 4) = K^2.
    const double wgc = std::sqrt(cubic_positive_root(5.0, 4.0, -K * K));
    const double pm = 90.0 - (std::atan(wgc) + std::atan(wgc / 2)) * 180.0 / std::numbers::pi;
    CHECK(rel_close(j.get("gain_crossover")->number, wgc, kTol));
    CHECK(rel_close(j.get("phase_margin_deg")->number, pm, kTol));
    // The closed loop: roots of s^3 + 3 s^2 + 2 s + K, stable for K < 6.
    const report::Json& poles = *j.get("closed_loop_poles");
    REQUIRE(poles.array.size() == 3);
    for (const report::Json& p : poles.array) {
      const cd s(p.get("re")->number, p.get("im")->number);
      CHECK(std::abs(s * s * s + 3.0 * s * s + 2.0 * s + K) < kTol * 10);
      CHECK(rel_close(p.get("natural_frequency")->number, std::abs(s), kTol));
    }
    CHECK(j.get("closed_loop_stable")->boolean);
    // Printed: both margins and the poles.
    CHECK(r.out.find("gain margin   " ) != std::string::npos);
    CHECK(r.out.find("phase margin  ") != std::string::npos);
    CHECK(r.out.find("closed-loop poles:") != std::string::npos);
    CHECK(fs::file_size(dir / ("loop3__K=" + k + ".bode.png")) > 1000);
    fs::remove_all(dir);
  }
}

TEST_CASE("blocksim bode --loop: L = 1/T - 1 is K/(s(s+1)(s+2)), opened at either signal") {
  for (const char* at : {"e.out", "g.out"}) {
    CAPTURE(at);
    const fs::path dir = fresh_dir("loop_formula");
    const auto r = blocksim(std::string("bode ") + loop3() + " --loop " + at + " --w -2:2:41 --out " +
                            dir.string() + " --quiet");
    INFO(r.out);
    REQUIRE(r.status == 0);
    const Csv c = read_csv(dir / "loop3.bode.csv");
    REQUIRE(c.header == std::vector<std::string>{"w", "mag_db[L]", "phase_deg[L]"});
    REQUIRE(c.rows.size() == 41);
    for (const auto& row : c.rows) {
      const cd L = loop_tf(2.0, row[0]);
      // The phase of K/(jw(jw+1)(jw+2)) is -90 - atan(w) - atan(w/2): continuous from -90 to -270.
      const double phase = -90.0 - (std::atan(row[0]) + std::atan(row[0] / 2)) * 180 / std::numbers::pi;
      CHECK(std::abs(row[1] - 20 * std::log10(std::abs(L))) < kTol * 100);  // dB: 1e-8 relative in |L| is ~1e-7 dB
      CHECK(std::abs(row[2] - phase) < kTol * 100);
    }
    CHECK(rel_close(c.rows.front()[0], 0.01, 1e-15));
    CHECK(rel_close(c.rows.back()[0], 100.0, 1e-15));
    fs::remove_all(dir);
  }
}

TEST_CASE("blocksim bode: a MIMO response, columns per (output, input), phase unwrapped") {
  const fs::path dir = fresh_dir("mimo");
  const auto r = blocksim("bode " + mass_spring() +
                          " --input f.out --output x.out --output acc.out --w -1:1:5 --out " +
                          dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const Csv c = read_csv(dir / "mass_spring.bode.csv");
  REQUIRE(c.header == std::vector<std::string>{"w", "mag_db[x.out<-f.out]", "phase_deg[x.out<-f.out]",
                                               "mag_db[acc.out<-f.out]", "phase_deg[acc.out<-f.out]"});
  REQUIRE(c.rows.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    const double w = c.rows[k][0];
    CHECK(rel_close(w, std::pow(10.0, -1.0 + 0.5 * k), 1e-14));
    const cd s(0.0, w), den = 2.0 * s * s + 0.5 * s + 4.0;
    const double phase_x = -std::atan2(0.5 * w, 4.0 - 2 * w * w) * 180 / std::numbers::pi;  // 0 .. -180
    CHECK(std::abs(c.rows[k][1] - 20 * std::log10(std::abs(1.0 / den))) < 1e-6);
    CHECK(std::abs(c.rows[k][2] - phase_x) < 1e-6);
    CHECK(std::abs(c.rows[k][3] - 20 * std::log10(std::abs(s * s / den))) < 1e-6);
    CHECK(std::abs(c.rows[k][4] - (phase_x + 180.0)) < 1e-6);  // s^2 adds 180 deg
  }
  CHECK(fs::file_size(dir / "mass_spring.bode.png") > 1000);
  CHECK(fs::exists(dir / "mass_spring.bode.gp"));
  CHECK_FALSE(fs::exists(dir / "mass_spring.margins.json"));
  fs::remove_all(dir);
}

TEST_CASE("blocksim poles: eigenvalues with damping and natural frequency, printed and as JSON") {
  const fs::path dir = fresh_dir("poles");
  const auto r = blocksim("poles " + mass_spring() + " --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  // 2 s^2 + 0.5 s + 4: wn = sqrt(2), zeta = 0.25 / (2 wn).
  const double wn = std::sqrt(2.0), zeta = 0.25 / (2 * wn);
  CHECK(r.out.find("2 poles at t = 0 s:") != std::string::npos);
  CHECK(r.out.find("stable: every pole in the open left half-plane") != std::string::npos);
  const report::Json j = report::parse_json(tests::read_file(dir / "mass_spring.poles.json"));
  REQUIRE(j.get("poles")->array.size() == 2);
  for (const report::Json& p : j.get("poles")->array) {
    CHECK(rel_close(p.get("re")->number, -0.125, kTol));
    CHECK(rel_close(std::abs(p.get("im")->number), std::sqrt(2.0 - 0.125 * 0.125), kTol));
    CHECK(rel_close(p.get("damping")->number, zeta, kTol));
    CHECK(rel_close(p.get("natural_frequency")->number, wn, kTol));
  }
  CHECK(j.get("poles")->array[0].get("im")->number < 0);  // conjugate pair: negative first
  CHECK(j.get("stable")->boolean);
  // Without --out: printed only.
  const auto r2 = blocksim("poles " + mass_spring());
  CHECK(r2.status == 0);
  CHECK(r2.out.find("wrote") == std::string::npos);
  fs::remove_all(dir);
}

// The .mat's contents are read back with scipy.io.loadmat in python/tests/test_linearize.py.
#ifdef BLOCKSIM_MAT_PLUGIN
TEST_CASE("blocksim linearize --format: mat writes the .mat alone, both writes both") {
  const fs::path dir = fresh_dir("mat");
  auto r = blocksim("linearize " + mass_spring() + " --input f.out --output x.out --format mat --out " +
                    dir.string());
  INFO(r.out);
  CHECK(r.status == 0);
  CHECK(fs::file_size(dir / "mass_spring.linear.mat") > 100);
  CHECK_FALSE(fs::exists(dir / "mass_spring.linear.json"));
  fs::remove_all(dir);
  r = blocksim("linearize " + mass_spring() + " --input f.out --output x.out --format both --out " +
               dir.string());
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "mass_spring.linear.mat"));
  CHECK(fs::exists(dir / "mass_spring.linear.json"));
  CHECK(r.out.find("mass_spring.linear.json and ") != std::string::npos);
  fs::remove_all(dir);
}
#endif

TEST_CASE("blocksim bode --loop: a margin without a crossover is printed inf, recorded null with a reason") {
  const std::string file = tests::source_path("tests/data/bode/first_order.xml");
  const fs::path dir = fresh_dir("inf");
  // K = 0.5: |L| < 1 everywhere and the phase stays above -90 deg: both margins infinite.
  auto r = blocksim("bode " + file + " --loop e.out --out " + dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  CHECK(r.out.find("gain margin   inf (no phase crossover") != std::string::npos);
  CHECK(r.out.find("phase margin  inf (no gain crossover") != std::string::npos);
  report::Json j = report::parse_json(tests::read_file(dir / "first_order.margins.json"));
  for (const char* key : {"gain_margin", "gain_margin_db", "phase_crossover", "phase_margin_deg", "gain_crossover"}) {
    CAPTURE(key);
    REQUIRE(j.get(key) != nullptr);
    CHECK(j.get(key)->kind == report::Json::Kind::kNull);
  }
  CHECK(j.get("gain_margin_reason")->string.find("no phase crossover") != std::string::npos);
  CHECK(j.get("phase_margin_reason")->string.find("no gain crossover") != std::string::npos);
  // K = 2: |L(jw)| = 1 at w = sqrt(3), where the phase is -60 deg: PM = 120 deg; GM still inf.
  r = blocksim("bode " + file + " --loop e.out --set K=2 --out " + dir.string());
  REQUIRE(r.status == 0);
  j = report::parse_json(tests::read_file(dir / "first_order__K=2.margins.json"));
  CHECK(rel_close(j.get("gain_crossover")->number, std::sqrt(3.0), kTol));
  CHECK(rel_close(j.get("phase_margin_deg")->number, 120.0, kTol));
  CHECK(j.get("gain_margin")->kind == report::Json::Kind::kNull);
  CHECK(j.get("phase_margin_reason") == nullptr);
  // The closed loop s + 1 + K: one pole at -(1 + K).
  REQUIRE(j.get("closed_loop_poles")->array.size() == 1);
  CHECK(rel_close(j.get("closed_loop_poles")->array[0].get("re")->number, -3.0, kTol));
  fs::remove_all(dir);
}
