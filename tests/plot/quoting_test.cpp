// Tests of engine/infra/quoting.h, the one quoting of user text written into gnuplot scripts and DOT
// files: the exact literals, and what gnuplot and Graphviz read back from them (both programs
// are declared dependencies of plot/ and draw).

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/output/output.h"
#include "engine/infra/quoting.h"
#include "plot/gnuplot.h"
#include "plot/overlay.h"
#include "tests/support/shell.h"

namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("blocksim_quoting_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Texts that break a naive quoting: quotes of both kinds, backslashes (also last), gnuplot's
// backquote substitution and @macros, a newline that would start a new command, an escape.
std::vector<std::string> nasty(const fs::path& dir) {
  const std::string touch = "touch " + (dir / "pwned").string();
  return {"plain",
          "it's",
          "''",
          "'lead",
          "trail'",
          "a''''b",
          "say \"hi\"",
          "back\\",
          "\\n is not a newline",
          "a `" + touch + "` b",
          "@a $HOME ~ {x}",
          "T\nsystem('" + touch + "')\n#",
          "esc \x1b[31m red",
          "\xCF\x86_i"};
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("quoting: gnuplot literals are single-quoted, control characters become spaces") {
  CHECK(engine::gnuplot_text("plain") == "'plain'");
  CHECK(engine::gnuplot_text("it's") == "'it'.\"'\".'s'");
  CHECK(engine::gnuplot_text("''") == "''.\"'\".''.\"'\".''");
  CHECK(engine::gnuplot_text("a `cmd` \"q\" \\") == "'a `cmd` \"q\" \\'");
  CHECK(engine::gnuplot_text("T\nsystem('x')\r\t\x7f") == "'T system('.\"'\".'x'.\"'\".')   '");
  CHECK(engine::gnuplot_path("/a/it's.csv", "CSV file") == "'/a/it'.\"'\".'s.csv'");
  CHECK(engine::gnuplot_enhanced_body("a_b^c {d} @&~ \\") == "a\\_b\\^c \\{d\\} \\@\\&\\~ \\\\");
  CHECK(engine::gnuplot_lines("one\ntwo's") == "'one'.\"\\n\".'two'.\"'\".'s'");
  CHECK(engine::gnuplot_lines("x") == "'x'");
  CHECK(engine::gnuplot_comment("ends in \\") == "ends in \\ ");
  CHECK(engine::gnuplot_comment("a\nb") == "a b");
  CHECK(engine::visible_controls("a\nb\tc\x01") == "a\\nb\\tc\\x01");
  CHECK(engine::find_control("abc") == std::string::npos);
  CHECK(engine::find_control("ab\x7f") == 2);
}

TEST_CASE("quoting: a path with a control character is refused, naming it and the character") {
  CHECK_THROWS_WITH_AS(engine::gnuplot_path("run.csv\nsystem('x')", "plot: CSV file"),
                       "plot: CSV file 'run.csv\\nsystem('x')' holds a line feed (\\n) at byte "
                       "8: gnuplot cannot take a file name with control characters",
                       engine::QuotingError);
  CHECK_THROWS_WITH_AS(engine::gnuplot_path("a\x1b", "image"),
                       doctest::Contains("holds a control character (\\x1b) at byte 2"),
                       engine::QuotingError);
}

TEST_CASE("quoting: gnuplot reads every literal back as the text and runs nothing") {
  const fs::path dir = fresh_dir("gnuplot_round_trip");
  const auto texts = nasty(dir);
  std::string script, expected;
  for (const auto& t : texts) {
    script += "print " + engine::gnuplot_text(t) + "\n";
    expected += engine::controls_to_spaces(t) + "\n";
  }
  script += "print " + engine::gnuplot_lines("line 1 `x`\nline 2") + "\n";
  expected += "line 1 `x`\nline 2\n";
  script += "# " + engine::gnuplot_comment("a comment that ends in \\") + "\nprint 'after'\n";
  expected += "after\n";
  engine::write_file_atomic((dir / "q.gp").string(), script);
  const std::string printed = plot::run_gnuplot((dir / "q.gp").string());
  CHECK(printed == expected);
  CHECK(!fs::exists(dir / "pwned"));
}

TEST_CASE("quoting: DOT strings and record fields escape quotes, backslashes and record syntax") {
  CHECK(engine::dot_escape("a\"b") == "a\\\"b");
  CHECK(engine::dot_escape("a\\") == "a\\\\");
  CHECK(engine::dot_escape("l1\nl2\r\x01") == "l1\\nl2 ");
  CHECK(engine::dot_quoted("x\"];evil[") == "\"x\\\"];evil[\"");
  CHECK(engine::dot_record_field("{a}|<p> \"\\") == "\\{a\\}\\|\\<p\\> \\\"\\\\");
}

TEST_CASE("quoting: Graphviz shows every label and record field as the text") {
  const fs::path dir = fresh_dir("dot_round_trip");
  const std::vector<std::string> texts = {"it's",  "say \"hi\"", "back\\", "\\N \\G \\n",
                                          "{r}|<p>", "x\"];y[label=\"", "\xCF\x86_i"};
  std::string dot = "digraph " + engine::dot_quoted("g\"\\") + " {\n";
  for (std::size_t i = 0; i < texts.size(); ++i) {
    dot += "  a" + std::to_string(i) + " [label=" + engine::dot_quoted(texts[i]) + "];\n";
    dot += "  r" + std::to_string(i) + " [shape=record, label=\"{<p> port|" +
           engine::dot_record_field(texts[i]) + "}\"];\n";
  }
  dot += "}\n";
  engine::write_file_atomic((dir / "g.dot").string(), dot);
  const auto r = tests::run_shell("dot -Tsvg -o " + (dir / "g.svg").string() + " " +
                                  (dir / "g.dot").string());
  REQUIRE_MESSAGE(r.status == 0, r.out);
  // SVG text: the label, XML-escaped
  const std::string svg = read(dir / "g.svg");
  auto xml = [](const std::string& s) {
    std::string o;
    for (char c : s) {
      switch (c) {
        case '"': o += "&quot;"; break;
        case '\'': o += "&#39;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '&': o += "&amp;"; break;
        default: o += c;
      }
    }
    return o;
  };
  for (const auto& t : texts) {
    CAPTURE(t);
    const std::string shown = ">" + xml(t) + "</text>";
    // once as a plain label, once as a record field
    const auto first = svg.find(shown);
    REQUIRE(first != std::string::npos);
    CHECK(svg.find(shown, first + 1) != std::string::npos);
  }
}

TEST_CASE("overlay: titles, labels and column names reach gnuplot as text, nothing runs") {
  const fs::path dir = fresh_dir("overlay_inject");
  const std::string touch = "touch " + (dir / "pwned").string();
  const std::string col = "`" + touch + "`";
  engine::write_file_atomic((dir / "a.csv").string(), "t," + col + "\n0,1\n1,2\n");
  plot::Overlay o;
  o.csvs = {(dir / "a.csv").string()};
  o.ys = {col};
  o.labels = {"L\nsystem('" + touch + "')\n#"};
  o.title = "T `" + touch + "` \nsystem('" + touch + "')";
  o.xlabel = "x\nsystem('" + touch + "')";
  o.ylabel = "y `" + touch + "`";
  const std::string gp = plot::overlay_script(o, (dir / "p.png").string());
  CAPTURE(gp);
  CHECK(contains(gp, "set xlabel 'x system('.\"'\".'touch "));
  CHECK(contains(gp, "set ylabel 'y `touch "));
  plot::render_overlay(o, (dir / "p.png").string());
  CHECK(fs::exists(dir / "p.png"));
  CHECK(!fs::exists(dir / "pwned"));
}

TEST_CASE("overlay: --xlabel/--ylabel replace the column names, \"\" removes a label") {
  const fs::path dir = fresh_dir("overlay_labels");
  engine::write_file_atomic((dir / "a.csv").string(), "t,y\n0,1\n1,2\n");
  plot::Overlay o;
  o.csvs = {(dir / "a.csv").string()};
  o.ys = {"y"};
  std::string gp = plot::overlay_script(o, "/out.png");
  CHECK(contains(gp, "set xlabel 't' noenhanced"));  // defaults: the columns
  CHECK(contains(gp, "set ylabel 'y' noenhanced"));
  o.xlabel = "time [s]";
  o.ylabel = "";
  gp = plot::overlay_script(o, "/out.png");
  CHECK(contains(gp, "set xlabel 'time [s]' noenhanced"));
  CHECK(!contains(gp, "set ylabel"));
}

TEST_CASE("overlay: a vector column asked for by its name suggests an element") {
  const fs::path dir = fresh_dir("overlay_vector");
  engine::write_file_atomic((dir / "a.csv").string(), "t,r1[1],r1[2],r10\n0,1,2,3\n");
  plot::Overlay o;
  o.csvs = {(dir / "a.csv").string()};
  o.ys = {"r1"};
  CHECK_THROWS_WITH_AS(plot::overlay_script(o, "/out.png"),
                       doctest::Contains("has no column 'r1'; 'r1' is logged per element: give "
                                         "one, e.g. --y r1[1] (its columns: r1[1], r1[2])"),
                       std::runtime_error);
  o.ys = {"r"};  // no element columns named r[...]: the nearest names
  CHECK_THROWS_WITH_AS(plot::overlay_script(o, "/out.png"),
                       doctest::Contains("has no column 'r'; did you mean"), std::runtime_error);
}
