// Tests of figure text that follows the run: ${name?VALUE=TEXT|...} in captions, notes, labels
// and legend entries, and the shipped experiments' figures, whose captions name the path they
// were run with (plot/figure.h: substitute_params).

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>

#include "engine/infra/errors.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"
#include "plot/figure.h"
#include "tests/support/run_diagram.h"

namespace {

namespace fs = std::filesystem;
using Sets = std::vector<std::pair<std::string, std::string>>;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The figures of a shipped file (relative to the source tree) with `sets` applied.
std::vector<plot::Figure> figures_of(const std::string& file, const Sets& sets = {}) {
  engine::LoadOptions lo;
  lo.extra_tags = engine::kDiagramExtraTags;
  lo.overrides = sets;
  return plot::parse_figures(
      *engine::load_diagram(tests::source_path(file), tests::registry(), lo));
}

const plot::Figure& by_id(const std::vector<plot::Figure>& figs, const std::string& id) {
  for (const auto& f : figs)
    if (f.id == id)
      return f;
  FAIL("no figure " << id);
  return figs.front();
}

// The lines tests/plot/figure_text_extract.py reads from a figure's gnuplot script.
std::vector<std::string> text_lines(const plot::Figure& f) {
  std::vector<std::string> out = {"title " + f.title(), "note " + f.note};
  for (const auto& p : f.panels) {
    out.push_back("xlabel " + p.xlabel);
    out.push_back("ylabel " + p.ylabel);
    for (const auto& item : p.items) {
      const std::string& t =
          std::visit([](const auto& i) -> const std::string& { return i.pen.title; }, item);
      if (!t.empty())
        out.push_back("item " + t);
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// Load `body` as the children of a diagram in "figs.xml" (body line 1 is file line 2).
std::unique_ptr<engine::Diagram> load(const std::string& body, const Sets& sets = {}) {
  engine::LoadOptions options;
  options.extra_tags = engine::kDiagramExtraTags;
  options.overrides = sets;
  return engine::load_diagram_text("<diagram name=\"figs\">\n" + body + "</diagram>\n", "figs.xml",
                                   tests::registry(), options);
}

std::string parse_error(const std::string& body, const Sets& sets = {}) {
  try {
    plot::parse_figures(*load(body, sets));
  } catch (const engine::DiagramError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kPathParams =
    "<param name='path' type='string' value='line'/>\n<param name='c' value='1'/>\n";

}  // namespace

TEST_CASE("figure text: ${path?line=...|helix=...} is the text of the value the run used") {
  const std::string body =
      kPathParams +
      "<figure id='f' caption='${path?line=Straight line|helix=Helix c = ${c}|user=User path}: X'"
      " note='${path?helix=a helix|*=path ${path}}' xlabel='{c} ${path?line=s|*=t} [s]'>"
      "<series x='t' y='X' title='${path?line=centre on the line|*=centre}'/></figure>\n";
  auto figs = plot::parse_figures(*load(body));
  REQUIRE(figs.size() == 1);
  CHECK(figs[0].caption == "Straight line: X");
  CHECK(figs[0].note == "path line");  // * takes every other value; its text is substituted
  CHECK(figs[0].panels[0].xlabel == "1 s [s]");
  CHECK(std::get<plot::Series>(figs[0].panels[0].items[0]).pen.title == "centre on the line");

  figs = plot::parse_figures(*load(body, {{"path", "helix"}, {"c", "0.464"}}));
  CHECK(figs[0].caption == "Helix c = 0.464: X");  // a ${} inside the chosen text
  CHECK(figs[0].note == "a helix");
  CHECK(figs[0].panels[0].xlabel == "0.464 t [s]");
  CHECK(std::get<plot::Series>(figs[0].panels[0].items[0]).pen.title == "centre");

  figs = plot::parse_figures(*load(body, {{"path", "user"}}));
  CHECK(figs[0].caption == "User path: X");
  CHECK(figs[0].note == "path user");

  // A number parameter is compared by its printed value; the text keeps its spaces and '='.
  figs = plot::parse_figures(*load(
      kPathParams +
      "<figure id='f' caption='[${c?1= one = 1 |*=other}]'><series x='t' y='X'/></figure>\n"));
  CHECK(figs[0].caption == "[ one = 1 ]");
}

TEST_CASE("figure text: a wrong ${name?...} is located before the run, with what to write") {
  // a value no alternative names (and no *): which value, which alternatives, the fix
  std::string e = parse_error(
      kPathParams +
          "<figure id='f' caption='${path?line=Straight line|helix=Helix}'><series x='t' y='X'/>"
          "</figure>\n",
      {{"path", "user"}});
  CHECK(contains(e, "figs.xml:4"));
  CHECK(contains(e, "'caption'"));
  CHECK(contains(
      e, "path is 'user' in this run, and no alternative names it (alternatives: line, helix)"));
  CHECK(contains(e, "add user=TEXT, or *=TEXT"));

  // the parameter is misspelt: the parameters and a suggestion
  e = parse_error(kPathParams +
                  "<figure id='f' caption='${pth?line=Straight line|*=other}'><series x='t' "
                  "y='X'/></figure>\n");
  CHECK(contains(e, "figs.xml:4"));
  CHECK(contains(e, "\"${pth?...}\" is not a parameter of the diagram (parameters: path, c)"));
  CHECK(contains(e, "did you mean 'path'"));

  // a misspelt name in an alternative the run does not pick is an error all the same
  e = parse_error(
      kPathParams +
      "<figure id='f' note='${path?line=line|helix=Helix c = ${cc}}'><series x='t' y='X'/>"
      "</figure>\n");
  CHECK(contains(e, "figs.xml:4"));
  CHECK(contains(e, "'note'"));
  CHECK(contains(e, "\"${cc}\" is not a parameter"));

  // an alternative that is not VALUE=TEXT, a value given twice, a dotted path misspelt
  e = parse_error(kPathParams +
                  "<figure id='f'><series x='t' y='X' title='${path?line|*=x}'/></figure>\n");
  CHECK(contains(e, "'title'"));
  CHECK(contains(e, "alternative 'line' is not VALUE=TEXT"));
  e = parse_error(
      kPathParams +
      "<figure id='f' caption='${path?line=a|line=b}'><series x='t' y='X'/></figure>\n");
  CHECK(contains(e, "value 'line' is given twice"));
  e = parse_error(
      "<subsystem id='loop'><param name='path' type='string' value='line'/></subsystem>\n"
      "<figure id='f' caption='${loop.pth?line=a|*=b}'><series x='t' y='X'/></figure>\n");
  CHECK(contains(e, "figs.xml:3"));
  CHECK(contains(e, "did you mean 'loop.path'"));

  // choices nested without end: an error, not a recursion as deep as the text is long
  std::string deep;
  for (int k = 0; k < 20000; ++k) deep += "${path?line=";
  deep += "x";
  for (int k = 0; k < 20000; ++k) deep += "|*=}";
  e = parse_error(kPathParams + "<figure id='f' caption='" + deep +
                  "'><series x='t' y='X'/></figure>\n");
  CHECK(contains(e, "figs.xml:4"));
  CHECK(contains(e, "nested deeper than 16 choices"));
  std::string ok = "x";
  for (int k = 0; k < 16; ++k) ok = "${path?line=" + ok + "|*=}";
  CHECK(plot::parse_figures(*load(kPathParams + "<figure id='f' caption='" + ok +
                                  "'><series x='t' y='X'/></figure>\n"))[0]
            .caption == "x");
}

TEST_CASE("shipped experiments: with the files' values every figure's text is the baseline's") {
  // figure_text_defaults.txt holds the text the previous binary drew for each figure (its
  // gnuplot scripts, read by figure_text_extract.py), not anything this code produced.
  std::ifstream in(tests::source_path("tests/plot/figure_text_defaults.txt"));
  REQUIRE(in);
  std::map<std::string, std::map<std::string, std::vector<std::string>>> expected;  // file, id
  std::vector<std::string>* current = nullptr;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#')
      continue;
    if (line.rfind("== ", 0) == 0) {
      std::istringstream s(line.substr(3));
      std::string file, id;
      s >> file >> id;
      current = &expected[file][id];
      continue;
    }
    REQUIRE(current);
    current->push_back(line);
  }
  REQUIRE(expected.size() >= 14);  // every experiment of diagrams/arm and diagrams/cobot

  std::map<std::string, std::string> files;  // exp_*.xml -> its path in the source tree
  for (const auto& dir : fs::directory_iterator(tests::source_path("diagrams")))
    if (dir.is_directory())
      for (const auto& f : fs::directory_iterator(dir.path()))
        if (f.path().filename().string().rfind("exp_", 0) == 0 && f.path().extension() == ".xml")
          files[f.path().filename().string()] = f.path().string();

  int checked = 0;
  for (const auto& [file, figs] : expected) {
    CAPTURE(file);
    REQUIRE(files.count(file));
    const auto parsed = figures_of(files[file]);
    CHECK(parsed.size() == figs.size());  // no figure left out of the comparison
    for (const auto& [id, lines] : figs) {
      CAPTURE(id);
      CHECK(joined(text_lines(by_id(parsed, id))) == joined(lines));
      ++checked;
    }
  }
  CHECK(checked == 45);
}

TEST_CASE("shipped experiments: --set of the path titles the figures by that path") {
  // chapter 7: the straight-line closed loop run on the helix, and the helix runs on the line
  auto figs = figures_of("diagrams/cobot/exp_7_3_line.xml", {{"loop.path", "helix"}});
  CHECK(by_id(figs, "fig_7_6").title() == "Fig. 7.6 \u2014 Helix c = 1: workspace path");
  CHECK(by_id(figs, "fig_7_11").title() == "Fig. 7.11 \u2014 Helix c = 1: size");
  CHECK(by_id(figs, "fig_7_6").panels[1].xlabel == "Y [m]");  // not "(along the line)"
  CHECK(by_id(figs, "fig_7_6").panels[1].ylabel == "X - X_ref [cm]");
  figs =
      figures_of("diagrams/cobot/exp_7_3_line.xml", {{"loop.path", "helix"}, {"loop.c", "0.464"}});
  CHECK(by_id(figs, "fig_7_8").title() == "Fig. 7.8 \u2014 Helix c = 0.464: X, Y and theta");
  figs = figures_of("diagrams/cobot/exp_7_3_helix.xml", {{"loop.path", "line"}});
  CHECK(by_id(figs, "fig_7_12").title() == "Fig. 7.12 \u2014 Straight line: workspace path");
  figs = figures_of("diagrams/cobot/exp_7_3_helix_c0464.xml", {{"loop.path", "line"}});
  CHECK(by_id(figs, "fig_7_17").title() == "Fig. 7.17 \u2014 Straight line: size");
  figs = figures_of("diagrams/cobot/exp_7_3_line_steering_loop.xml", {{"loop.path", "helix"}});
  CHECK(by_id(figs, "fig_7_10_steering_loop").title() ==
        "Fig. 7.10 (loop) \u2014 Helix c = 1 with the steering loop: steering rates (body frame)");

  // chapter 5: the workspace reference of fig_5_2 takes a user path (R_user)
  figs = figures_of("diagrams/cobot/exp_5_3_line_free_resize.xml",
                    {{"ws.path", "user"}, {"ws.R_user", "0.464 + 0.1*s, s, 0"}});
  CHECK(by_id(figs, "fig_5_8").caption == "Free-resize reference speed dl_i/ds, user path");
  CHECK(by_id(figs, "fig_5_9").caption == "User path with free resize: centre and wheel paths");
  CHECK(by_id(figs, "fig_5_11").caption == "User path with free resize: wheel distances l_i");
  figs = figures_of("diagrams/cobot/exp_5_4_1_helix_fixed_c1.xml", {{"ws.path", "line"}});
  CHECK(by_id(figs, "fig_5_12").caption == "Straight line reference in the workspace");
  CHECK(text_lines(by_id(figs, "fig_5_12")).back() == "item R_3");
  CHECK(by_id(figs, "fig_5_13").caption == "Straight line, fixed size: centre and wheel paths");
  figs = figures_of("diagrams/cobot/exp_5_4_1_helix_fixed_c2.xml", {{"ws.c", "3"}});
  CHECK(by_id(figs, "fig_5_16").caption == "Helix, fixed size, c = 3: steering angles");
  figs = figures_of("diagrams/cobot/exp_5_4_2_helix_forced_resize.xml", {{"ws.path", "line"}});
  CHECK(by_id(figs, "fig_5_18").caption ==
        "Straight line with forced resize: centre and wheel paths");
  figs = figures_of("diagrams/cobot/exp_5_4_3_helix_free_resize.xml", {{"ws.path", "line"}});
  CHECK(by_id(figs, "fig_5_21").caption == "Free-resize reference speed dl_i/ds, straight line");

  // chapter 6: the note names the path and the helix values the estimator ran with
  figs = figures_of("diagrams/cobot/exp_6_1_arc_length_estimation.xml", {{"sim.c", "2"}});
  CHECK(contains(by_id(figs, "fig_6_3").note, "(helix a = 0.464 m, c = 2, e0 = "));
  figs = figures_of("diagrams/cobot/exp_6_1_arc_length_estimation.xml", {{"sim.path", "line"}});
  CHECK(contains(by_id(figs, "fig_6_3").note, "SPEC P-4 (straight line, e0 = "));

  // a legend entry that named a parameter's value literally
  figs = figures_of("diagrams/cobot/exp_7_3_line_resize_damping.xml", {{"G3", "20"}});
  CHECK(text_lines(by_id(figs, "fig_resize_damping"))[4] == "item printed (6.5), G3 = 20");
}
