// Every command that loads a diagram takes --include-path: the diagram
// tests/bad/cli/include_path/proj/top.xml includes scaled.xml, which only
// tests/bad/cli/include_path/lib holds, so each command fails without the option and succeeds
// with it. rerun adds its directories to the recorded ones; report passes them to its runs.

#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

tests::ShellResult blocksim(const std::string& args, const std::string& env = "") {
  return tests::run_shell(env + (env.empty() ? "" : " ") + std::string(BLOCKSIM_EXE) + " " + args);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_include_path_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kTop = tests::source_path("tests/bad/cli/include_path/proj/top.xml");
const std::string kLib = tests::source_path("tests/bad/cli/include_path/lib");

}  // namespace

TEST_CASE("include-path: run, check, graph, params, draw and sweep find the subsystem") {
  const fs::path dir = fresh_dir("commands");
  const std::string out = dir.string();
  const std::vector<std::string> commands{
      "run " + kTop + " --out " + out + "/run --quiet",
      "check " + kTop,
      "graph " + kTop + " -o " + out + "/g.dot",
      "params " + kTop,
      "draw " + kTop + " -o " + out + "/d.svg --quiet",
      "sweep " + kTop + " --vary s.gain_k=1,2 --out " + out + "/sweep --quiet",
  };
  for (const auto& c : commands) {
    CAPTURE(c);
    const auto without = blocksim(c);
    CHECK(without.status != 0);
    CHECK(without.out.find("scaled.xml") != std::string::npos);
    const auto with = blocksim(c + " --include-path " + kLib);
    CAPTURE(with.out);
    CHECK(with.status == 0);
  }
  CHECK(blocksim("params " + kTop + " --include-path " + kLib).out.find("s.gain_k") !=
        std::string::npos);
  CHECK(fs::exists(dir / "run" / "top.csv"));
  CHECK(fs::exists(dir / "sweep" / "sweep.csv"));
  // every point's record can be rerun: its argv carries the --include-path
  CHECK(blocksim("rerun " + (dir / "sweep" / "top__s.gain_k=2.json").string() + " --out " + out +
                 "/again --quiet").status == 0);
}

TEST_CASE("include-path: rerun of a run that used BLOCKSIM_PATH (recorded), and rerun's own") {
  const fs::path dir = fresh_dir("rerun");
  REQUIRE(blocksim("run " + kTop + " --out " + dir.string() + " --quiet",
                   "BLOCKSIM_PATH='" + kLib + "'").status == 0);
  const std::string rec = (dir / "top.json").string();
  // The record lists BLOCKSIM_PATH's directory: rerun finds the subsystem without it.
  const auto without = blocksim("rerun " + rec + " --out " + (dir / "a").string() + " --quiet");
  CAPTURE(without.out);
  CHECK(without.status == 0);
  CHECK(fs::exists(dir / "a" / "top.csv"));
  const auto with = blocksim("rerun " + rec + " --out " + (dir / "b").string() +
                             " --quiet --include-path " + kLib);
  CAPTURE(with.out);
  CHECK(with.status == 0);
  CHECK(fs::exists(dir / "b" / "top.csv"));
}

TEST_CASE("include-path: report passes it to its runs and pictures") {
  const fs::path dir = fresh_dir("report");
  std::ofstream(dir / "facts_t.json")
      << "{\"chapter\": \"T\", \"title\": \"t\", \"figures\": [{\"id\": \"fig_t\", \"number\": "
         "\"1.1\", \"title\": \"top\", \"experiments\": [\"" + kTop + "\"], \"diagram\": \"" +
             kTop + "\", \"spec\": {\"section\": \"1\", \"text\": \"K\"}, \"facts\": "
         "[{\"statement\": \"y is 3\", \"spec_value\": 3, \"metric\": \"initial(y)\", "
         "\"tol\": {\"abs\": 0}, \"why\": \"exact: 3 * 1\"}]}]}\n";
  const std::string pre = "report --facts " + (dir / "facts_t.json").string() + " --jobs 1 --out ";
  const auto without = blocksim(pre + (dir / "a").string());
  CHECK(without.status == 1);
  const auto with = blocksim(pre + (dir / "b").string() + " --include-path " + kLib);
  CAPTURE(with.out);
  CHECK(with.status == 0);
  CHECK(with.out.find("1 facts, 1 passed, 0 failed") != std::string::npos);
  CHECK(fs::exists(dir / "b" / "diagrams" / "top.svg"));
}
