// `blocksim linearize` through the built binary: the JSON record of a mass-spring-damper
// against its matrices written by hand, --set reaching the model, bad input.
// Fixture: tests/data/linearize/mass_spring.xml, x'' = (f - 0.5 x' - k x) / 2, k = 4.

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "report/json_read.h"
#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

std::string fixture() { return tests::source_path("tests/data/linearize/mass_spring.xml"); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_linearize_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

double at(const report::Json& m, std::size_t i, std::size_t j) {
  REQUIRE(m.kind == report::Json::Kind::kArray);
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

TEST_CASE("blocksim linearize writes DIR/<run name>.linear.json with A, B, C, D and the names") {
  const fs::path dir = fresh_dir("ok");
  const auto r = blocksim("linearize " + fixture() +
                          " --input f.out --output x.out --output acc.out --set k=6 --out " +
                          dir.string());
  INFO(r.out);
  REQUIRE(r.status == 0);
  const fs::path file = dir / "mass_spring__k=6.linear.json";
  REQUIRE(fs::exists(file));
  const report::Json j = report::parse_json(tests::read_file(file));
  for (const char* key :
       {"A", "B", "C", "D", "states", "inputs", "outputs", "t", "sample_time", "error_estimate"})
    CHECK_MESSAGE(j.get(key) != nullptr, key);
  // states v then x (block order): v' = (f - 0.5 v - 6 x) / 2, x' = v; central differences of
  // a linear map: rounding only (~1e-10), 1e-8 bounds it.
  const std::vector<std::string> st = names(*j.get("states"));
  REQUIRE(st.size() == 2);
  const int iv = st[0].rfind("v.", 0) == 0 ? 0 : 1, ix = 1 - iv;
  const report::Json& A = *j.get("A");
  CHECK(std::abs(at(A, iv, iv) + 0.25) < 1e-8);
  CHECK(std::abs(at(A, iv, ix) + 3.0) < 1e-8);
  CHECK(std::abs(at(A, ix, iv) - 1.0) < 1e-8);
  CHECK(std::abs(at(A, ix, ix)) < 1e-8);
  CHECK(std::abs(at(*j.get("B"), iv, 0) - 0.5) < 1e-8);
  CHECK(std::abs(at(*j.get("B"), ix, 0)) < 1e-8);
  CHECK(std::abs(at(*j.get("C"), 0, ix) - 1.0) < 1e-8);    // x.out = x
  CHECK(std::abs(at(*j.get("C"), 1, ix) + 3.0) < 1e-8);    // acc.out = (f - 0.5 v - 6 x) / 2
  CHECK(std::abs(at(*j.get("D"), 1, 0) - 0.5) < 1e-8);
  CHECK(names(*j.get("inputs")) == std::vector<std::string>{"f.out"});
  CHECK(names(*j.get("outputs")) == std::vector<std::string>{"x.out", "acc.out"});
  CHECK(j.get("t")->number == 0.0);
  CHECK(j.get("sample_time")->number == 0.0);
  CHECK(j.get("error_estimate")->number < 1e-8);
  fs::remove_all(dir);
}

TEST_CASE("blocksim linearize: bad input exits 1 or 2 with the option named, no file written") {
  const fs::path dir = fresh_dir("bad");
  auto r = blocksim("linearize " + fixture() + " --input f.nope --output x.out --out " +
                    dir.string());
  CHECK(r.status == 1);
  CHECK(r.out.find("mass_spring.xml") != std::string::npos);
  CHECK(r.out.find("--input 'f.nope': no such signal") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "mass_spring.linear.json"));

  r = blocksim("linearize " + fixture() + " --input f.out --output x.out --at 9 --out " +
               dir.string());
  CHECK(r.status == 1);
  CHECK(r.out.find("--at 9: the operating point time must lie in [0, 5]") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "mass_spring.linear.json"));

  r = blocksim("linearize " + fixture() + " --input f.out --out " + dir.string());
  CHECK(r.status == 2);
  CHECK(r.out.find("--output ADDR") != std::string::npos);
  fs::remove_all(dir);
}
