// `blocksim trim` through the built binary, and its op.json used by `linearize --at` and
// `run --initial`. Fixtures: tests/data/trim/pendulum.xml (m l^2 theta'' = -m g l sin(theta)
// - b theta' + tau; m = 0.5, l = 0.8, g = 9.81) and drift.xml (x' = 1 + u^2).

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "report/json_read.h"
#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

std::string pendulum() { return tests::source_path("tests/data/trim/pendulum.xml"); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_trim_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

const double kPi = std::acos(-1.0);
constexpr double g = 9.81, l = 0.8, m = 0.5;

double number(const report::Json& j, const std::string& object, const std::string& key,
              std::size_t i = 0) {
  const report::Json* o = j.get(object);
  REQUIRE(o != nullptr);
  const report::Json* v = o->get(key);
  REQUIRE_MESSAGE(v != nullptr, object << "." << key);
  if (v->kind == report::Json::Kind::kNumber) return v->number;
  REQUIRE(i < v->array.size());
  return v->array[i].number;
}

}  // namespace

TEST_CASE("blocksim trim: the inverted pendulum, then linearize --at its op.json: A's poles +-sqrt(g/l)") {
  const fs::path dir = fresh_dir("inverted");
  const auto r = blocksim("trim " + pendulum() +
                          " --input tau.out --fix-state theta=pi --set b=0 --output acc.out --out " +
                          dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const fs::path op = dir / "pendulum__b=0.op.json";
  REQUIRE(fs::exists(op));
  const report::Json j = report::parse_json(tests::read_file(op));
  for (const char* key : {"states", "inputs", "outputs", "residual", "t", "converged", "iterations"})
    CHECK_MESSAGE(j.get(key) != nullptr, key);
  CHECK(j.get("converged")->boolean);
  CHECK(number(j, "states", "theta") == kPi);  // fixed: written back exactly
  CHECK(std::abs(number(j, "states", "omega")) < 1e-10);
  // tau = m g l sin(pi) (1e-16 in doubles); Newton's residual 1e-12 bounds the error.
  CHECK(std::abs(number(j, "inputs", "tau.out") - m * g * l * std::sin(kPi)) < 1e-10);
  CHECK(std::abs(number(j, "outputs", "acc.out")) < 1e-9);
  CHECK(j.get("residual")->number < 1e-9);

  // Linearized there (b = 0): A = [0 g/l; 1 0] in the order (omega, theta): det = -g/l,
  // trace 0, poles +-sqrt(g/l). At the diagram's own initial state (theta = 0.3) the poles
  // would be imaginary: the op's states are what is linearized. The central differences'
  // rounding is ~eps |f| / h ~ 1e-10; 1e-7 leaves margin.
  const auto lr = blocksim("linearize " + pendulum() + " --set b=0 --input tau.out --output theta.out --at " +
                           op.string() + " --out " + dir.string());
  INFO(lr.out);
  REQUIRE(lr.status == 0);
  const report::Json lj = report::parse_json(tests::read_file(dir / "pendulum__b=0.linear.json"));
  const report::Json& A = *lj.get("A");
  REQUIRE(A.array.size() == 2);
  const double a = A.array[0].array[0].number, b = A.array[0].array[1].number;
  const double c = A.array[1].array[0].number, d = A.array[1].array[1].number;
  const double trace = a + d, det = a * d - b * c;
  CHECK(std::abs(trace) < 1e-7);
  REQUIRE(det < 0);
  CHECK(std::abs(std::sqrt(-det) - std::sqrt(g / l)) < 1e-7);
  fs::remove_all(dir);
}

TEST_CASE("blocksim run --initial op.json: the pendulum stays at its equilibrium theta = pi/4") {
  const fs::path dir = fresh_dir("initial");
  const auto r = blocksim("trim " + pendulum() + " --input tau.out --fix-state theta[1]=pi/4 --run-name op --out " +
                          dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const report::Json j = report::parse_json(tests::read_file(dir / "op.op.json"));
  const double tau = number(j, "inputs", "tau.out");
  CHECK(std::abs(tau - m * g * l * std::sin(kPi / 4)) < 1e-10);

  // The torque goes into the source (a run has no input points), the states come from the op.
  std::ostringstream set;
  set.precision(17);
  set << tau;
  const auto run = blocksim("run " + pendulum() + " --set tau.value=" + set.str() + " --initial " +
                            (dir / "op.op.json").string() + " --run-name held --quiet --out " +
                            dir.string());
  INFO(run.out);
  REQUIRE(run.status == 0);
  CHECK(run.out.find("warning: ") != std::string::npos);  // the op's inputs are not applied
  std::ifstream csv(dir / "held.csv");
  std::string line;
  std::getline(csv, line);
  REQUIRE(line.rfind("t,theta,omega", 0) == 0);
  double worst = 0.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    std::string t, th, om;
    std::getline(row, t, ',');
    std::getline(row, th, ',');
    std::getline(row, om, ',');
    worst = std::max(worst, std::abs(std::stod(th) - kPi / 4));
    worst = std::max(worst, std::abs(std::stod(om)));
    ++rows;
  }
  CHECK(rows == 41);
  // The equilibrium is exact to the trim's residual (1e-12) and stable (b = 0.2); CVODE at
  // rtol 1e-10 on a constant solution stays far below 1e-9.
  CHECK(worst < 1e-9);
  fs::remove_all(dir);
}

TEST_CASE("blocksim trim with no solution: exit 1, the residual and the closest point, nothing written") {
  const fs::path dir = fresh_dir("none");
  const auto r = blocksim("trim " + tests::source_path("tests/data/trim/drift.xml") +
                          " --input u.out --out " + dir.string());
  INFO(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.find("no operating point found: residual 1 ") != std::string::npos);
  CHECK(r.out.find("d/dt x.x = 1") != std::string::npos);
  CHECK(r.out.find("input u.out = ") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "drift.op.json"));
  fs::remove_all(dir);
}
