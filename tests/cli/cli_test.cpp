// The blocksim command end to end: exit status, files written, messages. The binary's path
// comes from the build (BLOCKSIM_EXE).

#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/run_diagram.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string out;  // stdout and stderr together
};

Result blocksim(const std::string& args) {
  const fs::path log = fs::temp_directory_path() / ("blocksim_cli_" + std::to_string(::getpid()));
  const std::string cmd = std::string(BLOCKSIM_EXE) + " " + args + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  Result r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  r.out = ss.str();
  fs::remove(log);
  return r;
}

std::string read(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("blocksim_cli_test_" + name);
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST_CASE("run: the demo writes its CSV (header t,x,v, numbers only) and JSON metadata") {
  const fs::path dir = fresh_dir("demo");
  const Result r = blocksim("run " + tests::source_path("diagrams/demo/van_der_pol.xml") +
                            " --out " + dir.string() + " --quiet");
  CHECK(r.status == 0);
  const std::string csv = read(dir / "van_der_pol.csv");
  REQUIRE(csv.rfind("t,x,v\n0,2,0\n", 0) == 0);
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  CHECK(rows == 1 + 2001);  // header + t = 0, 0.01, ..., 20
  const std::string json = read(dir / "van_der_pol.json");
  CHECK(json.find("\"completed\": true") != std::string::npos);
  CHECK(json.find("\"content_hash\": \"") != std::string::npos);
  CHECK(json.find("\"rtol\": 1e-08") != std::string::npos);
  CHECK(json.find("\"steps\": ") != std::string::npos);
  CHECK(json.find("\"wall_seconds\": ") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "van_der_pol.csv.part"));
}

TEST_CASE("run: --set, --t-end and --solver override the file, and the metadata says so") {
  const fs::path dir = fresh_dir("override");
  const Result r =
      blocksim("run " + tests::source_path("diagrams/demo/van_der_pol.xml") + " --out " +
               dir.string() + " --set mu=2 --t-end 1 --solver rk4 --step 0.001 --quiet");
  CHECK(r.status == 0);
  const std::string json = read(dir / "van_der_pol.json");
  CHECK(json.find("\"method\": \"rk4\"") != std::string::npos);
  CHECK(json.find("\"t_end\": 1,") != std::string::npos);
  CHECK(json.find("\"mu\": \"2\"") != std::string::npos);
}

TEST_CASE("run: a solver failure keeps the rows computed, marks the run incomplete, exits 3") {
  const fs::path dir = fresh_dir("blowup");
  const Result r = blocksim("run " + tests::source_path("tests/data/cli/blowup.xml") +
                            " --out " + dir.string() + " --quiet");
  CHECK(r.status == 3);
  CHECK(r.out.find("simulation failed at t = ") != std::string::npos);
  CHECK(r.out.find("CV_") != std::string::npos);            // the CVODE flag name
  CHECK(r.out.find("block 'x' (Integrator)") != std::string::npos);  // the state that grew
  CHECK(r.out.find("INCOMPLETE") != std::string::npos);
  const std::string csv = read(dir / "blowup.csv");
  int rows = 0;
  for (char c : csv) rows += c == '\n';
  CHECK(rows == 1 + 10);  // t = 0 .. 0.9 were computed before the escape at t = 1
  const std::string json = read(dir / "blowup.json");
  CHECK(json.find("\"completed\": false") != std::string::npos);
  CHECK(json.find("\"error\": \"") != std::string::npos);
}

TEST_CASE("run: a diagram error exits 1 with file:line and writes nothing") {
  const fs::path dir = fresh_dir("bad");
  const fs::path bad = fs::temp_directory_path() / "blocksim_cli_bad.xml";
  std::ofstream(bad) << "<diagram name=\"b\" t_end=\"1\" solver=\"rk4\" step=\"0.1\" "
                        "output_step=\"0.1\">\n  <block id=\"g\" type=\"Gain\" k=\"2\"/>\n"
                        "</diagram>\n";
  const Result r = blocksim("run " + bad.string() + " --out " + dir.string());
  CHECK(r.status == 1);
  CHECK(r.out.find(bad.string() + ":2: block 'g' (Gain): input 'in' is not connected") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "blocksim_cli_bad.csv"));
  fs::remove(bad);
}

TEST_CASE("run: a usage error exits 2 and prints the usage") {
  const Result r = blocksim("run");
  CHECK(r.status == 2);
  CHECK(r.out.find("usage:") != std::string::npos);
  CHECK(blocksim("run x.xml --rtol abc").status == 2);
  CHECK(blocksim("frobnicate x.xml").status == 2);
}

TEST_CASE("run: matrix signals are logged column-major as name[r][c]") {
  const fs::path dir = fresh_dir("matrix");
  const Result r = blocksim("run " + tests::source_path("tests/data/cli/matrix.xml") +
                            " --out " + dir.string() + " --quiet");
  CHECK(r.status == 0);
  const std::string csv = read(dir / "matrix.csv");
  CHECK(csv.rfind("t,y[1],y[2],M[1][1],M[2][1],M[1][2],M[2][2]\n0,4,4,1,3,2,4\n", 0) == 0);
}

TEST_CASE("check prints the flattened blocks and the execution order") {
  const Result r = blocksim("check " + tests::source_path("diagrams/demo/van_der_pol.xml"));
  CHECK(r.status == 0);
  CHECK(r.out.find("execution order:") != std::string::npos);
  CHECK(r.out.find("x1  Integrator") != std::string::npos);
  CHECK(r.out.find("ok") != std::string::npos);
}

TEST_CASE("blocks documents every registered type, and one type in full") {
  const Result all = blocksim("blocks --list");
  CHECK(all.status == 0);
  for (const std::string& type : tests::registry().types()) {
    CAPTURE(type);
    CHECK(all.out.find("\t" + type + "\t") != std::string::npos);
  }
  const Result one = blocksim("blocks SteeringRate");
  CHECK(one.status == 0);
  CHECK(one.out.find("(4.1)") != std::string::npos);
  CHECK(one.out.find("phi_dot_i") != std::string::npos);
  CHECK(blocksim("blocks SteeringRat").status == 2);
}

TEST_CASE("graph prints Graphviz DOT of the flattened diagram") {
  const Result r = blocksim("graph " + tests::source_path("diagrams/demo/van_der_pol.xml"));
  CHECK(r.status == 0);
  CHECK(r.out.find("digraph") != std::string::npos);
  CHECK(r.out.find("x1\\nIntegrator") != std::string::npos);
  CHECK(r.out.find("out -> in1 [1]") != std::string::npos);
}

TEST_CASE("check warns when a user path's kN disagrees with finite differences of its T") {
  const Result r =
      blocksim("check " + tests::source_path("tests/data/cli/user_path_wrong_kN.xml"));
  CHECK(r.status == 0);  // a warning, not an error
  CHECK(r.out.find("warning: ") != std::string::npos);
  CHECK(r.out.find("block 'ref' (WorkspaceReference): user path: kN does not match the central "
                   "difference of T") != std::string::npos);
  CHECK(r.out.find("component 2 (Y)") != std::string::npos);
  CHECK(r.out.find("T does not match") == std::string::npos);  // T itself is right
}
