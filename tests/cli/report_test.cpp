// `blocksim report` end to end on small facts files written here: a wrong fact and a
// fact whose metric names no column show as failures, on the page and in the exit status; a
// failed experiment fails its facts and is marked; a malformed facts file is an error naming
// the element; another report file (tests/data/report/) changes what the page covers, a
// malformed one is an error naming the member. The real facts files are checked by the ctest
// test report.facts.

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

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
  std::string out;
};

Result blocksim(const std::string& args) {
  const tests::ShellResult r = tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
  return {r.status, r.out};
}

std::string read(const fs::path& p) { return tests::read_file(p); }

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("blocksim_report_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int count(const std::string& text, const std::string& part) {
  int n = 0;
  for (auto p = text.find(part); p != std::string::npos; p = text.find(part, p + 1)) ++n;
  return n;
}

// One figure of the cuboid experiment (Doc B Fig. 2.3: no states, one row) with `facts`.
std::string facts_file(const std::string& experiment, const std::string& facts) {
  return "{\"chapter\": \"T\", \"title\": \"test chapter\", \"figures\": [{\"id\": \"fig_2_3\","
         " \"number\": \"2.3\", \"title\": \"cuboid\", \"experiments\": [\"" + experiment + "\"],"
         " \"figure_files\": [\"fig_2_3_cuboid_transform\"],"
         " \"spec\": {\"section\": \"8.1\", \"text\": \"K-5\"}, \"facts\": [" + facts + "]}]}\n";
}

const std::string kRight =
    "{\"statement\": \"x of P_2 is a\", \"spec_value\": 0.3, \"metric\": \"initial(\\\"P_s[1][3]\\\")\","
    " \"tol\": {\"abs\": 0}, \"why\": \"exact\"}";
const std::string kWrong =
    "{\"statement\": \"DELIBERATELY WRONG: x of P_2 is 0.31\", \"spec_value\": 0.31,"
    " \"metric\": \"initial(\\\"P_s[1][3]\\\")\", \"tol\": {\"abs\": 1e-3}, \"why\": \"test\"}";
const std::string kNoColumn =
    "{\"statement\": \"a column that is not logged\", \"spec_value\": 1,"
    " \"metric\": \"initial(P_q)\", \"tol\": {\"rel\": 0.5}, \"why\": \"test\"}";

}  // namespace

TEST_CASE("report: a wrong fact and an unknown column fail, on the page and in the exit status") {
  const fs::path dir = fresh_dir("wrong");
  const std::string exp = tests::source_path("diagrams/arm/exp_2_2_cuboid_transform.xml");
  write(dir / "facts_t.json", facts_file(exp, kRight + ", " + kWrong + ", " + kNoColumn));
  const Result r = blocksim("report --facts " + (dir / "facts_t.json").string() + " --out " +
                            (dir / "out").string() + " --jobs 1");
  INFO(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.find("report: 3 facts, 1 passed, 2 failed; 1 experiments, 0 failed") != std::string::npos);
  CHECK(r.out.find("FAIL " + (dir / "facts_t.json").string() +
                   ": figures[0] (fig_2_3).facts[1] (Fig. 2.3): DELIBERATELY WRONG") != std::string::npos);
  CHECK(r.out.find("SPEC 0.31, measured 0.3 (\u00b10.001)") != std::string::npos);
  CHECK(r.out.find("unknown column 'P_q'") != std::string::npos);
  const std::string page = read(dir / "out" / "index.html");
  CHECK(page.find("id=\"facts-checked\">3<") != std::string::npos);
  CHECK(page.find("id=\"facts-passed\">1<") != std::string::npos);
  CHECK(page.find("id=\"facts-failed\">2<") != std::string::npos);
  CHECK(count(page, "<tr class=\"fact fail\">") == 2);
  CHECK(count(page, "<tr class=\"fact pass\">") == 1);
  CHECK(page.find("FAILURES") != std::string::npos);
  CHECK(page.find("unknown column &#39;P_q&#39;") == std::string::npos);  // not double-escaped
  CHECK(page.find("unknown column 'P_q'") != std::string::npos);
  // The figure and the block picture are there, by relative paths inside the folder.
  CHECK(fs::exists(dir / "out/figures/exp_2_2_cuboid_transform/fig_2_3_cuboid_transform.png"));
  CHECK(page.find("src=\"figures/exp_2_2_cuboid_transform/fig_2_3_cuboid_transform.png\"") !=
        std::string::npos);
  CHECK(page.find("src=\"diagrams/exp_2_2_cuboid_transform.svg\"") != std::string::npos);
  CHECK(page.find("<script") == std::string::npos);
  CHECK(page.find("http") == std::string::npos);  // no external resource

  // The right fact alone passes: exit 0.
  write(dir / "facts_ok.json", facts_file(exp, kRight));
  const Result ok = blocksim("report --facts " + (dir / "facts_ok.json").string() + " --out " +
                             (dir / "out_ok").string());
  INFO(ok.out);
  CHECK(ok.status == 0);
  CHECK(ok.out.find("report: 1 facts, 1 passed, 0 failed") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("report: a failed experiment fails its facts and is marked, the page is still written") {
  const fs::path dir = fresh_dir("failed_run");
  write(dir / "exp_broken.xml",
        "<diagram name='exp_broken' t_end='1' solver='rk4' step='0.01' output_step='0.01'>\n"
        "  <block id='c' type='Constnat' value='1'/>\n</diagram>\n");
  write(dir / "facts_t.json",
        facts_file("exp_broken.xml",
                   "{\"statement\": \"c is 1\", \"spec_value\": 1, \"metric\": \"final(c)\","
                   " \"tol\": {\"abs\": 0}, \"why\": \"exact\"}"));
  const Result r = blocksim("report --facts " + (dir / "facts_t.json").string() + " --out " +
                            (dir / "out").string());
  INFO(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.find("1 experiments, 1 failed") != std::string::npos);
  CHECK(r.out.find("experiment " + (dir / "exp_broken.xml").string() + " failed (exit 1)") !=
        std::string::npos);
  const std::string page = read(dir / "out" / "index.html");
  CHECK(page.find("id=\"experiments-failed\">1<") != std::string::npos);
  CHECK(page.find("FAILED (exit 1)") != std::string::npos);
  CHECK(page.find("unknown block type") != std::string::npos);  // the run's own message
  CHECK(count(page, "<tr class=\"fact fail\">") == 1);
  fs::remove_all(dir);
}

TEST_CASE("report: a malformed facts file is an error naming the file and the element") {
  const fs::path dir = fresh_dir("malformed");
  const std::string exp = tests::source_path("diagrams/arm/exp_2_2_cuboid_transform.xml");
  write(dir / "facts_t.json",
        facts_file(exp, "{\"statement\": \"s\", \"spec_value\": 1, \"metric\": \"final(t)\","
                        " \"tol\": {\"abs\": 0}}"));
  Result r = blocksim("report --facts " + (dir / "facts_t.json").string() + " --out " +
                      (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find((dir / "facts_t.json").string() +
                   ": figures[0] (fig_2_3).facts[0]: missing \"why\" (the reason for the tolerance)") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "index.html"));

  write(dir / "facts_t.json",
        facts_file(exp, "{\"statement\": \"s\", \"spec_value\": 1, \"metric\": \"max(x,,)\","
                        " \"tol\": {\"abs\": 0}, \"why\": \"w\", \"tolerance\": 1}"));
  r = blocksim("report --facts " + (dir / "facts_t.json").string() + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("facts[0]: metric \"max(x,,)\"") != std::string::npos);

  write(dir / "facts_t.json",
        facts_file(exp, "{\"statement\": \"s\", \"spec_value\": 1, \"metric\": \"final(t)\","
                        " \"tol\": {\"abs\": 0}, \"why\": \"w\", \"tolerance\": 1}"));
  r = blocksim("report --facts " + (dir / "facts_t.json").string() + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("unknown member \"tolerance\"") != std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("report: --out must be new, empty or an earlier report (it replaces runs/, figures/)") {
  const fs::path dir = fresh_dir("out_dir");
  const std::string exp = tests::source_path("diagrams/arm/exp_2_2_cuboid_transform.xml");
  write(dir / "facts_t.json", facts_file(exp, kRight));
  fs::create_directories(dir / "results" / "figures");
  write(dir / "results" / "figures" / "keep.png", "not a report's");
  const Result r = blocksim("report --facts " + (dir / "facts_t.json").string() + " --out " +
                            (dir / "results").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("is not empty and holds no earlier report") != std::string::npos);
  CHECK(fs::exists(dir / "results" / "figures" / "keep.png"));
  // An earlier report is replaced.
  const std::string again = "report --facts " + (dir / "facts_t.json").string() + " --out " +
                            (dir / "report").string();
  CHECK(blocksim(again).status == 0);
  CHECK(blocksim(again).status == 0);
  CHECK(fs::exists(dir / "report" / "index.html"));
  fs::remove_all(dir);
}

TEST_CASE("report: another report file changes what the report covers and how the page names it") {
  // tests/data/report/report_small.json: one document whose folder doc/ holds one facts file
  // and two experiments, one of them named by no fact.
  const fs::path dir = fresh_dir("report_file");
  const std::string file = tests::source_path("tests/data/report/report_small.json");
  const Result r = blocksim("report --report-file " + file + " --out " + (dir / "out").string());
  INFO(r.out);
  CHECK(r.status == 0);
  CHECK(r.out.find("report: 2 experiments, 1 diagram pictures") != std::string::npos);
  CHECK(r.out.find("report: 1 facts, 1 passed, 0 failed; 2 experiments, 0 failed") != std::string::npos);
  const std::string page = read(dir / "out" / "index.html");
  CHECK(page.find("<title>small test report</title>") != std::string::npos);
  CHECK(page.find("<h1>small test report</h1>\n<p class=\"meta\">The gain of <i>The Test "
                  "Document</i> [Doc T] against REF. Generated ") != std::string::npos);
  CHECK(page.find("<h3>test chapter one: a gain</h3>") != std::string::npos);
  CHECK(page.find("<blockquote><b>REF 1.1:</b> y = 3 c with c = 2</blockquote>") != std::string::npos);
  CHECK(page.find("<th>REF statement</th><th>REF value</th>") != std::string::npos);
  CHECK(page.find("<p class=\"meta\">Figures of the test runs that no section shows.</p>") !=
        std::string::npos);
  // Both experiments of doc/ ran (exp_t_extra is named by no fact), nothing of the default one.
  CHECK(count(page, "<tr class=\"experiment pass\">") == 2);
  CHECK(page.find("doc/exp_t_extra.xml</code>") != std::string::npos);
  CHECK(fs::exists(dir / "out" / "runs" / "exp_t_extra.csv"));
  CHECK(page.find("Resizable") == std::string::npos);
  CHECK(page.find("SPEC") == std::string::npos);
  CHECK(page.find("diagrams/cobot") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("report: --facts without a report file: the built-in title and introduction") {
  // Run where there is no diagrams/report.json: the page names no document.
  const fs::path dir = fresh_dir("no_report_file");
  const std::string exp = tests::source_path("diagrams/arm/exp_2_2_cuboid_transform.xml");
  write(dir / "facts_t.json", facts_file(exp, kRight));
  const auto r = tests::run_shell("cd " + dir.string() + " && " + BLOCKSIM_EXE +
                                    " report --facts facts_t.json --out out");
  INFO(r.out);
  CHECK(r.status == 0);
  const std::string page = read(dir / "out" / "index.html");
  CHECK(page.find("<h1>blocksim conformance report</h1>\n<p class=\"meta\">The experiments of the "
                  "facts files against the facts stated about each figure. Generated ") !=
        std::string::npos);
  CHECK(page.find("Doc A") == std::string::npos);
  // Without --facts there is nothing to check: the message says what is missing.
  const auto none = tests::run_shell("cd " + dir.string() + " && " + BLOCKSIM_EXE +
                                       " report --out out2");
  CHECK(none.status == 1);
  CHECK(none.out.find("report: no report file diagrams/report.json") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out2"));
  fs::remove_all(dir);
}

TEST_CASE("report: a malformed report file is an error naming the file and the member") {
  const fs::path dir = fresh_dir("bad_report_file");
  fs::create_directories(dir / "doc");
  const std::string head = "{\"title\": \"t\", \"intro\": \"of {Doc X}\", \"other_figures\": \"o\", ";
  write(dir / "r1.json", head + "\"documents\": [{\"id\": \"Doc T\", \"title\": \"T\", \"folder\": \"doc\"}]}");
  Result r = blocksim("report --report-file " + (dir / "r1.json").string() + " --out " +
                      (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find((dir / "r1.json").string() +
                   ": \"intro\": {Doc X} names no document (documents: Doc T)") != std::string::npos);
  write(dir / "r2.json", head + "\"documents\": [{\"id\": \"Doc X\", \"title\": \"T\", \"folder\": \"nodir\"}]}");
  r = blocksim("report --report-file " + (dir / "r2.json").string() + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find((dir / "r2.json").string() + ": documents[0] (Doc X): \"folder\": no folder '" +
                   (dir / "nodir").string() + "'") != std::string::npos);
  write(dir / "r3.json", head + "\"documents\": [{\"id\": \"Doc X\", \"title\": \"T\", \"folder\": \"doc\","
                                " \"italics\": true}]}");
  r = blocksim("report --report-file " + (dir / "r3.json").string() + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("documents[0] (Doc X): unknown member \"italics\"") != std::string::npos);
  // A document whose folder holds no facts file, and no --facts: nothing to check.
  write(dir / "r4.json", head + "\"documents\": [{\"id\": \"Doc X\", \"title\": \"T\", \"folder\": \"doc\"}]}");
  r = blocksim("report --report-file " + (dir / "r4.json").string() + " --out " + (dir / "out").string());
  CHECK(r.status == 1);
  CHECK(r.out.find("report: no facts files (" + (dir / "doc" / "facts_*.json").string()) !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out" / "index.html"));
  fs::remove_all(dir);
}
