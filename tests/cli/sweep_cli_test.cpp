// `blocksim sweep` and `blocksim sweep-merge` end to end through the built binary: the manifest
// against each run's own CSV (the metrics recomputed here, not by the code under test), a failed
// run inside a sweep, --shard over 3 processes merged equal to the unsharded sweep, usage errors.
// Fixture: tests/data/sweep/riccati.xml, x' = a x^2, x(0) = b, t_end 1 (short runs).

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"
#include "tests/support/tolerances.h"

namespace fs = std::filesystem;

namespace {

struct Out {
  int status = -1;
  std::string text;  // stdout and stderr
};

Out sh(const std::string& command) {
  const tests::ShellResult r = tests::run_shell(command);
  return {r.status, r.out};
}

Out blocksim(const std::string& args) { return sh(std::string(BLOCKSIM_EXE) + " " + args); }

std::string riccati() { return tests::source_path("tests/data/sweep/riccati.xml"); }

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_sweep_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

std::string read(const fs::path& p) { return tests::read_file(p); }

// A CSV as rows of fields (RFC 4180 quoting; the manifests here have one line per row).
std::vector<std::vector<std::string>> read_csv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read(p));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields{""};
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quoted) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          fields.back() += '"';
          ++i;
        } else if (c == '"') {
          quoted = false;
        } else {
          fields.back() += c;
        }
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        fields.emplace_back();
      } else {
        fields.back() += c;
      }
    }
    rows.push_back(fields);
  }
  return rows;
}

// A run's CSV as columns by name.
std::map<std::string, std::vector<double>> read_run(const fs::path& p) {
  const auto rows = read_csv(p);
  std::map<std::string, std::vector<double>> cols;
  REQUIRE(rows.size() >= 2);
  for (std::size_t r = 1; r < rows.size(); ++r)
    for (std::size_t c = 0; c < rows[0].size(); ++c) cols[rows[0][c]].push_back(std::stod(rows[r][c]));
  return cols;
}

// The manifest without its wall_s column (the one field that differs between equal sweeps).
std::string without_wall(const fs::path& manifest) {
  const auto rows = read_csv(manifest);
  REQUIRE_FALSE(rows.empty());
  std::size_t wall = 0;
  while (wall < rows[0].size() && rows[0][wall] != "wall_s") ++wall;
  REQUIRE(wall < rows[0].size());
  std::string out;
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c)
      if (c != wall) out += r[c] + "\x1f";
    out += "\n";
  }
  return out;
}

const std::string kMetrics =
    " --metric x_end='final(x)' --metric peak_sq='max(x_sq)' --metric area='integral(x)'"
    " --metric x_03='at(0.3, x)' --metric x_mean='mean(x)'";

}  // namespace

TEST_CASE("sweep: the manifest lists every point, its metrics recomputed from its own CSV") {
  const fs::path dir = fresh_dir("manifest");
  const Out r = blocksim("sweep " + riccati() + " --vary a=-1,0.5 --vary b=1:0.5:1.5" + kMetrics +
                         " --jobs 2 --quiet --out " + dir.string());
  INFO(r.text);
  REQUIRE(r.status == 0);
  const auto m = read_csv(dir / "sweep.csv");
  REQUIRE(m.size() == 1 + 4);
  CHECK(m[0] == std::vector<std::string>{"index", "run", "a", "b", "status", "wall_s", "x_end",
                                         "peak_sq", "area", "x_03", "x_mean", "message"});
  const std::vector<std::pair<std::string, std::string>> expected{
      {"-1", "1"}, {"-1", "1.5"}, {"0.5", "1"}, {"0.5", "1.5"}};  // last axis fastest
  // The manifest prints shortest round-trip doubles of sums over the same CSV values: only the
  // summation order may differ, so 1e-12 relative.
  const tests::Tol tol{1e-14, 1e-12};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const auto& row = m[i + 1];
    CAPTURE(i);
    CHECK(row[0] == std::to_string(i));
    CHECK(row[1] == "riccati__a=" + expected[i].first + "__b=" + expected[i].second);
    CHECK(row[2] == expected[i].first);
    CHECK(row[3] == expected[i].second);
    CHECK(row[4] == "completed");
    CHECK(std::stod(row[5]) > 0.0);
    CHECK(row[11].empty());
    REQUIRE(fs::exists(dir / (row[1] + ".json")));
    auto c = read_run(dir / (row[1] + ".csv"));
    const auto& t = c["t"];
    const auto& x = c["x"];
    const auto& xsq = c["x_sq"];
    const std::size_t n = t.size();
    REQUIRE(n == 9);  // t = 0, 0.125, ..., 1
    double peak = xsq[0], area = 0, mean = 0;
    for (std::size_t k = 0; k < n; ++k) {
      peak = std::max(peak, xsq[k]);
      mean += x[k] / static_cast<double>(n);
      if (k) area += 0.5 * (t[k] - t[k - 1]) * (x[k] + x[k - 1]);
    }
    // t = 0.3 lies between rows 2 (0.25) and 3 (0.375)
    const double x03 = x[2] + (0.3 - t[2]) / (t[3] - t[2]) * (x[3] - x[2]);
    CHECK_NEAR(std::stod(row[6]), x[n - 1], tol);
    CHECK_NEAR(std::stod(row[7]), peak, tol);
    CHECK_NEAR(std::stod(row[8]), area, tol);
    CHECK_NEAR(std::stod(row[9]), x03, tol);
    CHECK_NEAR(std::stod(row[10]), mean, tol);
    // and the run is the point's: x(1) = b / (1 - a b) to the solver's accuracy (rtol 1e-10,
    // global error ~3e-8 relative on this growing solution)
    const double a = std::stod(expected[i].first), b = std::stod(expected[i].second);
    CHECK_NEAR(x[n - 1], b / (1 - a * b), tests::Tol{1e-9, 1e-6});
  }
  const std::string json = read(dir / "sweep.json");
  CHECK(json.find("\"points\": 4,") != std::string::npos);
  CHECK(json.find("\"shard\": null") != std::string::npos);
  CHECK(json.find("\"vary\": [\"a=-1,0.5\", \"b=1:0.5:1.5\"]") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "sweep.csv.part"));
  // Each run's record is a `blocksim run` command: rerun reproduces the point.
  const std::string rec = read(dir / "riccati__a=0.5__b=1.json");
  CHECK(rec.find("\"a\": \"0.5\"") != std::string::npos);
  const fs::path again = fresh_dir("manifest_rerun");
  const Out rr = blocksim("rerun " + (dir / "riccati__a=0.5__b=1.json").string() + " --out " +
                          again.string() + " --quiet");
  INFO(rr.text);
  CHECK(rr.status == 0);
  CHECK(read(again / "riccati__a=0.5__b=1.csv") == read(dir / "riccati__a=0.5__b=1.csv"));
}

TEST_CASE("sweep: a failed run and a rejected value are recorded, the sweep goes on, exit 3") {
  const fs::path dir = fresh_dir("failed");
  const Out r = blocksim("sweep " + riccati() + " --vary 'a=-1,2,1/,0.5' --metric x_end='final(x)'"
                         " --quiet --out " + dir.string());
  INFO(r.text);
  CHECK(r.status == 3);
  CHECK(r.text.find("2 of 4 runs failed") != std::string::npos);
  const auto m = read_csv(dir / "sweep.csv");
  REQUIRE(m.size() == 5);
  CHECK(m[1][3] == "completed");
  CHECK(m[2][3] == "failed");  // a = 2: x = 1/(1 - 2t) escapes at t = 0.5
  CHECK(m[2][6].find("simulation failed at t = ") != std::string::npos);
  CHECK(m[2][6].find("block 'x' (Integrator)") != std::string::npos);
  // its partial CSV is kept and its final(x) is the last row computed
  const auto c = read_run(dir / (m[2][1] + ".csv"));
  CHECK(c.at("t").back() < 0.5);
  CHECK(std::stod(m[2][5]) == c.at("x").back());
  CHECK(read(dir / (m[2][1] + ".json")).find("\"completed\": false") != std::string::npos);
  CHECK(m[3][3] == "error");  // "1/" is not an expression
  CHECK(m[3][6].find("riccati.xml:") != std::string::npos);
  CHECK(m[3][5] == "nan");
  CHECK_FALSE(fs::exists(dir / (m[3][1] + ".csv")));
  CHECK(m[4][3] == "completed");  // after the failures the sweep went on
}

TEST_CASE("sweep: --shard over 3 processes, merged, equals the unsharded sweep") {
  const fs::path base = fresh_dir("shard");
  const std::string grid =
      "sweep " + riccati() + " --vary a=-1:0.5:0.5 --vary b=0.5,1" + kMetrics + " --quiet";
  const Out whole = blocksim(grid + " --out " + (base / "whole").string());
  REQUIRE(whole.status == 0);
  // three processes at once, each in its own directory (as on three machines)
  std::string cmd;
  for (int k = 1; k <= 3; ++k)
    cmd += std::string(BLOCKSIM_EXE) + " " + grid + " --shard " + std::to_string(k) + "/3 --out " +
           (base / ("s" + std::to_string(k))).string() + " & ";
  const Out shards = sh(cmd + "wait");
  INFO(shards.text);
  for (int k = 1; k <= 3; ++k) {
    const fs::path d = base / ("s" + std::to_string(k));
    const std::string stem = "sweep.shard-" + std::to_string(k) + "-of-3";
    REQUIRE(fs::exists(d / (stem + ".csv")));
    CHECK(read(d / (stem + ".json")).find("\"shard\": {\"k\": " + std::to_string(k) +
                                          ", \"n\": 3}") != std::string::npos);
    // shard k holds the indices i with i % 3 == k - 1
    const auto rows = read_csv(d / (stem + ".csv"));
    for (std::size_t i = 1; i < rows.size(); ++i) CHECK(std::stol(rows[i][0]) % 3 == k - 1);
  }
  const std::string dirs = (base / "s1").string() + " " + (base / "s2").string() + " " +
                           (base / "s3").string();
  const Out merged = blocksim("sweep-merge " + dirs + " --out " + (base / "merged").string());
  INFO(merged.text);
  REQUIRE(merged.status == 0);
  CHECK(without_wall(base / "merged" / "sweep.csv") == without_wall(base / "whole" / "sweep.csv"));
  CHECK(read_csv(base / "whole" / "sweep.csv").size() == 1 + 8);

  // A shard missing, a shard given twice, a shard of another sweep: refused, nothing written.
  const Out missing = blocksim("sweep-merge " + (base / "s1").string() + " " +
                               (base / "s3").string() + " --out " + (base / "m2").string());
  CHECK(missing.status == 2);
  CHECK(missing.text.find("3 of 8 indices missing: 1, 4, 7") != std::string::npos);
  CHECK(missing.text.find("shards not given (of 3): 2") != std::string::npos);
  CHECK_FALSE(fs::exists(base / "m2" / "sweep.csv"));
  const Out twice = blocksim("sweep-merge " + dirs + " " + (base / "s2").string() + " --out " +
                             (base / "m3").string());
  CHECK(twice.status == 2);
  CHECK(twice.text.find("indices listed more than once: 1 (in ") != std::string::npos);
  const Out other = blocksim(grid + " --metric extra='min(x)' --shard 2/3 --out " +
                             (base / "other").string());
  REQUIRE(other.status == 0);
  const Out mixed = blocksim("sweep-merge " + (base / "s1").string() + " " +
                             (base / "other").string() + " " + (base / "s3").string() + " --out " +
                             (base / "m4").string());
  CHECK(mixed.status == 2);
  CHECK(mixed.text.find("come from different sweeps") != std::string::npos);
}

TEST_CASE("sweep: usage and diagram errors before any run are located and exit 2") {
  const fs::path dir = fresh_dir("usage");
  const std::string pre = "sweep " + riccati() + " --out " + dir.string() + " ";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"--vary a", "--vary a: expected PATH=v1,v2,... or PATH=a:step:b"},
      {"--vary a=0:0:1", "--vary a=0:0:1: the step must not be 0"},
      {"--vary a=0:x:1", "the step of a:step:b is not a number: 'x'"},
      {"--vary a=1,2 --vary b=1,2,3 --zip", "need the same length: a has 2, b has 3"},
      {"--vary a=1,2 --metric 'm=max(x,,)'", "--metric m: metric \"max(x,,)\" at character 7"},
      {"--vary a=1,2 --metric 'm=max(x_sqr)'", "unknown column 'x_sqr' (did you mean 'x_sq'?)"},
      {"--vary aa=1,2", "--vary aa=1,2: "},
      {"--vary a=1 --shard 4/3", "--shard expects K/N with 1 <= K <= N"},
      {"--vary a=1 --jobs -1", "--jobs expects a whole number"},
      {"--metric 'm=final(x)'", "sweep needs at least one --vary"},
  };
  for (const auto& c : cases) {
    const Out r = blocksim(pre + c.args);
    CAPTURE(c.args);
    CAPTURE(r.text);
    CHECK(r.status == 2);
    CHECK(r.text.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "sweep.csv"));
  }
  const Out no_out = blocksim("sweep " + riccati() + " --vary a=1");
  CHECK(no_out.status == 2);
  CHECK(no_out.text.find("sweep needs --out DIR") != std::string::npos);
  const Out bad_file = blocksim("sweep " + tests::source_path("tests/data/cli/no_such.xml") +
                                " --vary a=1 --out " + dir.string());
  CHECK(bad_file.status == 2);
  CHECK_FALSE(fs::exists(dir / "sweep.csv"));
}

TEST_CASE("sweep: Ctrl-C or SIGTERM stops the runs, writes the manifest of what finished, exits 130") {
  const fs::path dir = fresh_dir("interrupt");
  // Runs of about 10 s each (Van der Pol to t = 1e5): the interrupt comes during the first.
  const std::string cmd = std::string(BLOCKSIM_EXE) + " sweep " +
                          tests::source_path("diagrams/demo/van_der_pol.xml") +
                          " --vary mu=1,2,3 --t-end 1e5 --output-step 10 --quiet --out " +
                          dir.string();
  const Out r = sh("(" + cmd + " & pid=$!; sleep 1.5; kill -INT $pid; wait $pid; echo rc=$?)");
  INFO(r.text);
  CHECK(r.text.find("rc=130") != std::string::npos);
  CHECK(r.text.find("sweep interrupted: ") != std::string::npos);
  const auto m = read_csv(dir / "sweep.csv");
  REQUIRE_FALSE(m.empty());
  CHECK(m[0][0] == "index");
  CHECK(m.size() < 1 + 3);
  CHECK(read(dir / "sweep.json").find("\"interrupted\": true") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "sweep.csv.part"));
  // SIGTERM (a batch scheduler's time limit) stops it the same way
  fs::remove_all(dir);
  const Out t = sh("(" + cmd + " & pid=$!; sleep 1.5; kill -TERM $pid; wait $pid; echo rc=$?)");
  INFO(t.text);
  CHECK(t.text.find("rc=130") != std::string::npos);
  CHECK(fs::exists(dir / "sweep.csv"));
}
