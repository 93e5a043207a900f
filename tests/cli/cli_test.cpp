// The blocksim command end to end: exit status, files written, messages. The binary's path
// comes from the build (BLOCKSIM_EXE).

#include <doctest/doctest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status = -1;
  std::string out;  // stdout and stderr together
};

Result blocksim(const std::string& args, const std::string& cwd = "") {
  const tests::ShellResult r = tests::run_shell((cwd.empty() ? "" : "cd '" + cwd + "' && ") +
                                                std::string(BLOCKSIM_EXE) + " " + args);
  return {r.status, r.out};
}

std::string read(const fs::path& p) { return tests::read_file(p); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_cli_test_" + std::to_string(::getpid()) + "_" + name);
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
  const std::string json = read(dir / "van_der_pol__mu=2.json");  // run name from --set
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
  const fs::path bad =
      fs::temp_directory_path() / ("blocksim_cli_bad_" + std::to_string(::getpid()) + ".xml");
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

TEST_CASE("check warns when a user path's kN disagrees with the second derivative of R") {
  const Result r =
      blocksim("check " + tests::source_path("tests/data/cli/user_path_wrong_kN.xml"));
  CHECK(r.status == 0);  // a warning, not an error
  CHECK(r.out.find("warning: ") != std::string::npos);
  CHECK(r.out.find("block 'ref' (WorkspaceReference): user path: kN does not match d2R/ds2") !=
        std::string::npos);
  CHECK(r.out.find("component 2 (Y)") != std::string::npos);
  CHECK(r.out.find("T does not match") == std::string::npos);  // T itself is right
}

TEST_CASE("run: --set by path, run names, and the record's version, commit, files and values") {
  const fs::path dir = fresh_dir("record");
  const std::string exp = tests::source_path("diagrams/cobot/exp_7_3_line.xml");
  // The G3 sweep of the README: each run keeps its own files.
  for (const char* g3 : {"5", "20"}) {
    const Result r = blocksim("run " + exp + " --set loop.G3=" + g3 + " --t-end 0.05 --out " +
                              dir.string() + " --quiet");
    CHECK(r.status == 0);
  }
  REQUIRE(fs::exists(dir / "exp_7_3_line__loop.G3=5.csv"));
  REQUIRE(fs::exists(dir / "exp_7_3_line__loop.G3=20.csv"));
  const std::string json = read(dir / "exp_7_3_line__loop.G3=20.json");
  CHECK(json.find("\"blocksim_version\": \"0.1.0\"") != std::string::npos);
  CHECK(json.find("\"source_commit\": \"") != std::string::npos);
  CHECK(json.find("\"start_time\": \"20") != std::string::npos);
  CHECK(json.find("Z\",") != std::string::npos);  // UTC
  CHECK(json.find("\"overrides\": {\"loop.G3\": \"20\"}") != std::string::npos);
  CHECK(json.find("{\"path\": \"closed_loop_7_3.xml\", \"sha256\": \"") != std::string::npos);
  CHECK(json.find("\"loop.ctrl.rfb_1.G3\": \"20\"") != std::string::npos);  // as evaluated
  CHECK(json.find("\"loop.ctrl.G4\": \"0\"") != std::string::npos);
  CHECK(json.find("\"set loop.G3\"") == std::string::npos);  // the overrides once
  // --run-name.
  CHECK(blocksim("run " + exp + " --set loop.G3=5 --t-end 0.01 --run-name mine --out " +
                 dir.string() + " --quiet").status == 0);
  CHECK(fs::exists(dir / "mine.csv"));
  CHECK(blocksim("run " + exp + " --run-name a/b --out " + dir.string()).status == 2);
  // The user's first try names the paths that exist.
  const Result bad = blocksim("check " + exp + " --set G3=5");
  CHECK(bad.status == 1);
  CHECK(bad.out.find("unknown parameter 'G3' (the diagram has no parameters); did you mean "
                     "'loop.G3', 'loop.ctrl.G3'") != std::string::npos);
}

TEST_CASE("params: path, value, unit, type, where defined and what it feeds") {
  const Result r = blocksim("params " + tests::source_path("diagrams/cobot/exp_7_3_line.xml"));
  CHECK(r.status == 0);
  CHECK(r.out.find("path ") == 0);
  const auto line = [&](const std::string& path) {
    const auto at = r.out.find("\n" + path + " ");
    REQUIRE_MESSAGE(at != std::string::npos, path);
    return r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
  };
  const std::string g3 = line("loop.G3");
  CHECK(g3.find(" 10 ") != std::string::npos);
  CHECK(g3.find("closed_loop_7_3.xml:23 (set at ") != std::string::npos);
  CHECK(g3.find("exp_7_3_line.xml:11)") != std::string::npos);
  CHECK(g3.find("loop.ctrl.G3") != std::string::npos);
  const std::string q0 = line("loop.plant.q0");
  CHECK(q0.find("m, m, rad, m") != std::string::npos);
  CHECK(q0.find("vector") != std::string::npos);
}

TEST_CASE("rerun: runs a record again, refuses when a diagram file changed unless --force") {
  const fs::path dir = fresh_dir("rerun");
  fs::create_directories(dir / "d");
  fs::copy_file(tests::source_path("diagrams/demo/van_der_pol.xml"), dir / "d" / "vdp.xml");
  const std::string out = (dir / "out").string();
  REQUIRE(blocksim("run " + (dir / "d" / "vdp.xml").string() + " --set mu=2 --t-end 1 --out " +
                   out + " --quiet").status == 0);
  const fs::path record = dir / "out" / "vdp__mu=2.json";
  const std::string first = read(dir / "out" / "vdp__mu=2.csv");
  fs::remove(dir / "out" / "vdp__mu=2.csv");
  CHECK(blocksim("rerun " + record.string() + " --quiet").status == 0);
  CHECK(read(dir / "out" / "vdp__mu=2.csv") == first);  // same command, same numbers
  {
    std::ofstream f(dir / "d" / "vdp.xml", std::ios::app);
    f << "<!-- edited -->\n";
  }
  const Result changed = blocksim("rerun " + record.string() + " --quiet");
  CHECK(changed.status == 1);
  CHECK(changed.out.find("rerun: " + (dir / "d" / "vdp.xml").string() + " changed since the run") !=
        std::string::npos);
  CHECK(changed.out.find("--force") != std::string::npos);
  CHECK(blocksim("rerun " + record.string() + " --force --quiet").status == 0);
}

TEST_CASE("rerun: a run made with relative paths reruns from any directory (the record's cwd)") {
  const fs::path dir = fresh_dir("rerun_cwd");
  fs::create_directories(dir / "d");
  fs::create_directories(dir / "elsewhere");
  fs::copy_file(tests::source_path("diagrams/demo/van_der_pol.xml"), dir / "d" / "vdp.xml");
  // Relative diagram and --out, run from `dir`.
  REQUIRE(blocksim("run d/vdp.xml --set mu=2 --t-end 1 --out out --quiet", dir.string()).status ==
          0);
  const fs::path record = dir / "out" / "vdp__mu=2.json";
  CHECK(read(record).find("\"cwd\": \"" + fs::canonical(dir).string() + "\"") !=
        std::string::npos);
  const std::string first = read(dir / "out" / "vdp__mu=2.csv");
  fs::remove(dir / "out" / "vdp__mu=2.csv");
  // From another directory (where d/vdp.xml does not exist), by a relative record path.
  const Result r = blocksim("rerun ../out/vdp__mu=2.json --quiet", (dir / "elsewhere").string());
  INFO(r.out);
  CHECK(r.status == 0);
  CHECK(read(dir / "out" / "vdp__mu=2.csv") == first);  // written where the run wrote it
  CHECK_FALSE(fs::exists(dir / "elsewhere" / "out"));
  // --out given to rerun is relative to the directory rerun is called from.
  CHECK(blocksim("rerun ../out/vdp__mu=2.json --out again --quiet", (dir / "elsewhere").string())
            .status == 0);
  CHECK(read(dir / "elsewhere" / "again" / "vdp__mu=2.csv") == first);
  // A changed file is still found and named from another directory.
  {
    std::ofstream f(dir / "d" / "vdp.xml", std::ios::app);
    f << "<!-- edited -->\n";
  }
  const Result changed = blocksim("rerun " + record.string() + " --quiet", "/");
  CHECK(changed.status == 1);
  CHECK(changed.out.find("rerun: d/vdp.xml changed since the run") != std::string::npos);
}

TEST_CASE("run --figures: one folder per run, caption with the value used, footer, and a file "
          "without figures warns") {
  const fs::path dir = fresh_dir("figures");
  const std::string file = tests::source_path("tests/data/cli/vdp_figure.xml");
  const std::string figs = (dir / "figures").string();
  Result r = blocksim("run " + file + " --out " + dir.string() + " --figures " + figs + " --quiet");
  REQUIRE(r.status == 0);
  const fs::path gp = dir / "figures" / "vdp_figure" / "fig_vdp.gp";
  CHECK(fs::exists(dir / "figures" / "vdp_figure" / "fig_vdp.png"));
  std::string script = read(gp);
  CHECK(script.find("Van der Pol, mu = 1") != std::string::npos);
  CHECK(script.find("run vdp_figure \u00b7 parameters as in the file") != std::string::npos);
  CHECK(script.find("csv = here('../../vdp_figure.csv')") != std::string::npos);

  // a --set run shows its value and its override
  r = blocksim("run " + file + " --out " + dir.string() + " --figures " + figs +
               " --set mu=2.5 --quiet");
  REQUIRE(r.status == 0);
  CHECK(r.out.find("warning") == std::string::npos);
  // (its folder is the run's name: the file stem, or a name derived from --set once runs are
  // named after their overrides; find it)
  script.clear();
  for (const auto& e : fs::directory_iterator(dir / "figures")) {
    const std::string s = read(e.path() / "fig_vdp.gp");
    if (s.find("Van der Pol, mu = 2.5") != std::string::npos) script = s;
  }
  REQUIRE(!script.empty());
  CHECK(script.find("--set mu=2.5") != std::string::npos);

  r = blocksim("run " + tests::source_path("diagrams/demo/van_der_pol.xml") + " --out " +
               dir.string() + " --figures " + figs + " --quiet");
  CHECK(r.status == 0);
  CHECK(r.out.find("warning: ") != std::string::npos);
  CHECK(r.out.find("declares no <figure>") != std::string::npos);
  CHECK(!fs::exists(dir / "figures" / "van_der_pol"));
}

TEST_CASE("draw: every diagram file in diagrams/ renders to SVG (Graphviz), subsystem files too") {
  const fs::path dir = fresh_dir("draw");
  fs::create_directories(dir);
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(tests::source_path("diagrams"))) {
    if (e.path().extension() != ".xml") continue;
    const fs::path out = dir / (e.path().stem().string() + ".svg");
    const Result r = blocksim("draw " + e.path().string() + " -o " + out.string() + " --quiet");
    CAPTURE(e.path().string());
    CAPTURE(r.out);
    CHECK(r.status == 0);
    const std::string svg = read(out);
    CHECK(svg.find("<svg") != std::string::npos);
    CHECK(svg.find("</svg>") != std::string::npos);
    CHECK(!fs::exists(out.string() + ".part"));
    ++n;
  }
  CHECK(n >= 30);  // 24 cobot + 5 arm + 1 demo files when this was written
}

TEST_CASE("draw: records with named ports, clusters, signal names and sizes, --depth collapses") {
  const fs::path dir = fresh_dir("draw_dot");
  fs::create_directories(dir);
  const std::string file = tests::source_path("diagrams/cobot/fig_5_4_steering_rate.xml");
  const fs::path dot = dir / "fig.dot";
  Result r = blocksim("draw " + file + " -o " + dot.string());
  REQUIRE(r.status == 0);
  CHECK(r.out.find("(7 free inputs)") != std::string::npos);
  std::string text = read(dot);
  // SteeringRate's record: its three inputs and its output, by name
  CHECK(text.find("{{<i_n_u_i> u_i|<i_n_t_i> t_i|<i_n_kn_i> kn_i}|rate\\nSteeringRate|"
                  "{<o_n_phi_dot_i> phi_dot_i}}") != std::string::npos);
  CHECK(text.find("subgraph cluster_") != std::string::npos);      // ref: fig_5_6 subsystem
  CHECK(text.find("ref : fig_5_6_reference_wheel") != std::string::npos);
  CHECK(text.find("label=\"t_i [2]\"") != std::string::npos);       // name and size
  CHECK(text.find("label=\"R [3]\"") != std::string::npos);         // a free input, size 3
  CHECK(text.find("free input R") != std::string::npos);

  r = blocksim("draw " + file + " --depth 0 -o " + dot.string());
  REQUIRE(r.status == 0);
  text = read(dot);
  CHECK(text.find("subgraph cluster_") == std::string::npos);  // everything below is one box
  CHECK(text.find("subsystem fig_5_4_steering_rate") != std::string::npos);

  r = blocksim("draw " + file + " --depth -1");
  CHECK(r.status == 2);
}

TEST_CASE("check and graph accept a subsystem file: its inports are free inputs, not errors") {
  const std::string file = tests::source_path("diagrams/cobot/fig_6_5_feedback.xml");
  Result r = blocksim("check " + file);
  CAPTURE(r.out);
  CHECK(r.status == 0);
  CHECK(r.out.find("free inputs (inports of this subsystem file") != std::string::npos);
  CHECK(r.out.find("not connected") == std::string::npos);
  r = blocksim("graph " + file);
  CHECK(r.status == 0);
  CHECK(r.out.find("digraph") != std::string::npos);
  // run still refuses it: a simulation needs every input
  r = blocksim("run " + file + " --out " + fresh_dir("free_run").string() + " --quiet");
  CHECK(r.status == 1);
  CHECK(r.out.find("is not connected") != std::string::npos);
}

TEST_CASE("plot: overlays columns of several runs, a wrong column names the file's columns") {
  const fs::path dir = fresh_dir("plot");
  const std::string file = tests::source_path("diagrams/demo/van_der_pol.xml");
  REQUIRE(blocksim("run " + file + " --out " + (dir / "a").string() + " --quiet").status == 0);
  REQUIRE(blocksim("run " + file + " --out " + (dir / "b").string() + " --set mu=3 --quiet")
              .status == 0);
  const std::string a = (dir / "a" / "van_der_pol.csv").string();
  std::string b;  // its name follows the run name (the stem, with the --set values once named so)
  for (const auto& e : fs::directory_iterator(dir / "b"))
    if (e.path().extension() == ".csv") b = e.path().string();
  REQUIRE(!b.empty());
  const fs::path png = dir / "overlay.png";
  Result r = blocksim("plot " + a + " " + b + " --x t --y x --y v --label 'mu=1' --label 'mu=3' -o " +
                      png.string());
  CAPTURE(r.out);
  REQUIRE(r.status == 0);
  const std::string img = read(png);
  REQUIRE(img.size() > 24);
  CHECK(img.substr(1, 3) == "PNG");
  // width and height (big-endian, IHDR): 900 x 600
  auto be = [&](int at) {
    return (static_cast<unsigned char>(img[at]) << 24) | (static_cast<unsigned char>(img[at + 1]) << 16) |
           (static_cast<unsigned char>(img[at + 2]) << 8) | static_cast<unsigned char>(img[at + 3]);
  };
  CHECK(be(16) == 900);
  CHECK(be(20) == 600);
  CHECK(!fs::exists(png.string() + ".part"));
  CHECK(!fs::exists(png.string() + ".gp.part"));

  r = blocksim("plot " + a + " --y vv -o " + (dir / "bad.png").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("has no column 'vv'") != std::string::npos);
  CHECK(r.out.find("did you mean 'v'") != std::string::npos);
  CHECK(!fs::exists(dir / "bad.png"));
  r = blocksim("plot " + a + " " + b + " --y v --label one -o " + (dir / "bad.png").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("1 --label for 2 CSV files") != std::string::npos);
  CHECK(blocksim("plot " + a + " -o x.png").status == 2);  // no --y
}
