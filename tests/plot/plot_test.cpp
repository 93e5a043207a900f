// Tests of plot/: the <figure> format (parse_figures), the column translation of figure
// expressions, and rendering with gnuplot (a declared dependency: these tests fail without it).

#include <cmath>
#include <unistd.h>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "engine/model/diagram.h"
#include "engine/infra/errors.h"
#include "engine/output/output.h"
#include "engine/model/registry.h"
#include "engine/running/simulation.h"
#include "engine/loading/extra_tags.h"
#include "engine/loading/xml_loader.h"
#include "plot/figure.h"
#include "plot/gnuplot.h"
#include "plot/overlay.h"

namespace {

namespace fs = std::filesystem;
using engine::DiagramError;

// Load `body` as the children of a diagram in "figs.xml"; body line 1 is file line 2.
std::unique_ptr<engine::Diagram> load(const std::string& body) {
  static const engine::Registry registry;
  engine::LoadOptions options;
  options.extra_tags = engine::kDiagramExtraTags;
  return engine::load_diagram_text("<diagram name=\"figs\">\n" + body + "</diagram>\n", "figs.xml",
                                   registry, options);
}

// The DiagramError message of parsing `body`, or "(no error)".
std::string parse_error(const std::string& body) {
  try {
    plot::parse_figures(*load(body));
  } catch (const DiagramError& e) {
    return e.what();
  }
  return "(no error)";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A synthetic run: the unit circle x = cos t, y = sin t with heading phi = t + pi/2 and a
// triangle of "wheels" around it; 201 rows over one turn.
engine::Log circle_log() {
  engine::Log log;
  log.columns = {"t", "X", "Y", "phi", "x1", "y1", "x2", "y2", "x3", "y3", "r[1]", "r[2]"};
  const int n = 201;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / (n - 1);
    const double X = std::cos(t), Y = std::sin(t);
    std::vector<double> row = {t, X, Y, t + M_PI / 2};
    for (int i = 0; i < 3; ++i) {
      const double a = t + 2 * M_PI * i / 3;
      row.push_back(X + 0.2 * std::cos(a));
      row.push_back(Y + 0.2 * std::sin(a));
    }
    row.push_back(X);
    row.push_back(Y);
    log.data.insert(log.data.end(), row.begin(), row.end());
  }
  return log;
}

// A fresh, empty output directory for one test case (left in place for inspection).
fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("blocksim_plot_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string write_csv(const fs::path& dir, const engine::Log& log) {
  const std::string path = (dir / "run.csv").string();
  engine::write_file_atomic(path, engine::csv_text(log));
  return path;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian); {0, 0} if not a PNG.
std::pair<std::uint32_t, std::uint32_t> png_size(const std::string& bytes) {
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 24 || bytes.compare(0, 8, signature) != 0 || bytes.compare(12, 4, "IHDR"))
    return {0, 0};
  auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

const char* kFig59 = R"xml(<figure id="fig_5_9" number="5.9" caption="Straight line: paths"
        xlabel="x [m]" ylabel="y [m]" aspect="equal" size="900x700" legend="outside right top"
        note="profile: SPEC proposal P-1" x_range="[-1.5 1.5]" y_range="[* 2]">
  <series x="X" y="Y" style="line" width="3" title="centre"/>
  <series x="x1" y="y1" title="wheel 1" color="dark-blue"/>
  <series x="r[1]" y="r[2]" style="cross" every="20" point_size="2" title="reference"/>
  <arrows x="x1" y="y1" dx="cos(phi)" dy="sin(phi)" scale="0.3" every="50" title="tangent"/>
  <polygon x="x1 x2 x3" y="y1 y2 y3" every="100" title="robot"/>
</figure>
)xml";

const char* kFig78 = R"xml(<figure id="fig_7_8" number="7.8" caption="X, Y, θ vs time" layout="3x1"
        xlabel="t [s]" size="800x900">
  <panel ylabel="X [m]">
    <series x="t" y="X" title="measured"/>
    <series x="t" y="x1" style="cross" every="10" title="reference"/>
  </panel>
  <panel ylabel="Y [m]" legend="off"> <series x="t" y="Y"/> </panel>
  <panel ylabel="θ [rad]" xlabel="time [s]" y_range="[0 7]"> <series x="t" y="phi"/> </panel>
</figure>
)xml";

}  // namespace

// ---- parsing ------------------------------------------------------------------------------------

TEST_CASE("parse_figures: a single-panel figure with every element, Fig. 5.9") {
  const auto d = load(kFig59);
  const auto figs = plot::parse_figures(*d);
  REQUIRE(figs.size() == 1);
  const plot::Figure& f = figs[0];
  CHECK(f.id == "fig_5_9");
  CHECK(f.title() == "Fig. 5.9 \u2014 Straight line: paths");
  CHECK(f.note == "profile: SPEC proposal P-1");
  CHECK(f.width == 900);
  CHECK(f.height == 700);
  CHECK(f.rows == 1);
  CHECK(f.cols == 1);
  CHECK(f.loc.str() == "figs.xml:2");
  REQUIRE(f.panels.size() == 1);
  const plot::Panel& p = f.panels[0];
  CHECK(p.xlabel == "x [m]");
  CHECK(p.ylabel == "y [m]");
  CHECK(p.aspect_equal);
  CHECK(p.legend == "outside right top");
  CHECK(p.x_range.lo == -1.5);
  CHECK(p.x_range.hi == 1.5);
  CHECK(!p.y_range.lo);
  CHECK(p.y_range.hi == 2.0);
  REQUIRE(p.items.size() == 5);

  const auto& centre = std::get<plot::Series>(p.items[0]);
  CHECK(centre.x == "X");
  CHECK(centre.y == "Y");
  CHECK(centre.pen.style == plot::Style::kLine);
  CHECK(centre.pen.width == 3.0);
  CHECK(centre.pen.every == 1);
  CHECK(centre.pen.title == "centre");
  CHECK(centre.loc.str() == "figs.xml:5");
  const auto& wheel = std::get<plot::Series>(p.items[1]);
  CHECK(wheel.pen.color == "dark-blue");
  CHECK(!wheel.pen.width);
  const auto& ref = std::get<plot::Series>(p.items[2]);
  CHECK(ref.x == "r[1]");
  CHECK(ref.pen.style == plot::Style::kCross);
  CHECK(ref.pen.every == 20);
  CHECK(ref.point_size == 2.0);
  const auto& arrows = std::get<plot::Arrows>(p.items[3]);
  CHECK(arrows.dx == "cos(phi)");
  CHECK(arrows.dy == "sin(phi)");
  CHECK(arrows.scale == 0.3);
  CHECK(arrows.pen.every == 50);
  const auto& robot = std::get<plot::Polygon>(p.items[4]);
  CHECK(robot.x == std::vector<std::string>{"x1", "x2", "x3"});
  CHECK(robot.y == std::vector<std::string>{"y1", "y2", "y3"});
  CHECK(robot.pen.style == plot::Style::kDashed);  // the default for polygons
  CHECK(robot.pen.every == 100);
}

TEST_CASE("parse_figures: panels take the figure's attributes as defaults, Fig. 7.8") {
  const auto figs = plot::parse_figures(*load(kFig78));
  REQUIRE(figs.size() == 1);
  const plot::Figure& f = figs[0];
  CHECK(f.rows == 3);
  CHECK(f.cols == 1);
  CHECK(f.width == 800);
  REQUIRE(f.panels.size() == 3);
  CHECK(f.panels[0].xlabel == "t [s]");  // inherited
  CHECK(f.panels[0].ylabel == "X [m]");
  CHECK(f.panels[0].legend.empty());  // default placement
  CHECK(f.panels[1].legend == "off");
  CHECK(f.panels[2].xlabel == "time [s]");  // overridden
  CHECK(f.panels[2].ylabel == "θ [rad]");
  CHECK(f.panels[2].y_range.hi == 7.0);
  CHECK(f.panels[0].items.size() == 2);
  CHECK(f.panels[1].loc.str() == "figs.xml:8");
}

TEST_CASE("parse_figures: panels without layout stack as Nx1 - defaults of a bare figure") {
  const auto figs = plot::parse_figures(*load(
      "<figure id='a'><panel><series x='t' y='X'/></panel><panel><series x='t' y='Y'/></panel>"
      "</figure>\n<figure id='b'><series x='t' y='X'/></figure>\n"));
  REQUIRE(figs.size() == 2);
  CHECK(figs[0].rows == 2);
  CHECK(figs[0].cols == 1);
  CHECK(figs[1].width == 900);
  CHECK(figs[1].height == 650);
  CHECK(figs[1].title().empty());
  CHECK(!figs[1].panels[0].aspect_equal);
}

TEST_CASE("parse_figures: every malformed figure is an error with file:line and the fix") {
  struct Case {
    const char* name;
    std::string xml;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"unknown attribute, with suggestion",
       "<figure id='f' captoin='x'>\n <series x='t' y='X'/></figure>\n",
       {"figs.xml:2:", "figure 'f': unknown attribute 'captoin'", "known: id, number, caption",
        "did you mean 'caption'"}},
      {"unknown series attribute",
       "<figure id='f'>\n <series x='t' y='X' colour='red'/></figure>\n",
       {"figs.xml:3:", "figure 'f' <series>: unknown attribute 'colour'", "did you mean 'color'"}},
      {"unknown child",
       "<figure id='f'>\n <serie x='t' y='X'/></figure>\n",
       {"figs.xml:3:", "unknown element <serie>", "known: panel, series, arrows, polygon",
        "did you mean 'series'"}},
      {"unknown child of a panel",
       "<figure id='f'><panel>\n <series x='t' y='X'/><arrow/></panel></figure>\n",
       {"figs.xml:3:", "figure 'f' panel 1: unknown element <arrow>", "did you mean 'arrows'"}},
      {"child of a series",
       "<figure id='f'>\n <series x='t' y='X'>\n<series x='t' y='X'/></series></figure>\n",
       {"figs.xml:4:", "<series> takes attributes only"}},
      {"missing id",
       "<figure caption='c'>\n <series x='t' y='X'/></figure>\n",
       {"figs.xml:2:", "<figure> is missing required attribute 'id'"}},
      {"id that is not a file stem",
       "<figure id='a/b'><series x='t' y='X'/></figure>\n",
       {"figs.xml:2:", "attribute id=\"a/b\": expected a file stem"}},
      {"missing series y",
       "<figure id='f'>\n <series x='t'/></figure>\n",
       {"figs.xml:3:", "figure 'f' <series> is missing required attribute 'y'"}},
      {"bad layout '3x'",
       "<figure id='f' layout='3x'><panel><series x='t' y='X'/></panel></figure>\n",
       {"figs.xml:2:", "layout=\"3x\": expected \"RxC\""}},
      {"bad size",
       "<figure id='f' size='900'><series x='t' y='X'/></figure>\n",
       {"figs.xml:2:", "size=\"900\": expected \"WxH\" in pixels"}},
      {"tiny size",
       "<figure id='f' size='50x50'><series x='t' y='X'/></figure>\n",
       {"size=\"50x50\": expected \"WxH\" in pixels, each 100..10000"}},
      {"more panels than layout cells",
       "<figure id='f' layout='1x2'><panel><series x='t' y='X'/></panel>"
       "<panel><series x='t' y='X'/></panel><panel><series x='t' y='X'/></panel></figure>\n",
       {"figs.xml:2:", "layout=\"1x2\": expected room for all 3 panels (1x2 has 2 cells)"}},
      {"layout without panels",
       "<figure id='f' layout='2x1'><series x='t' y='X'/></figure>\n",
       {"figs.xml:2:", "layout=\"2x1\" needs <panel> children"}},
      {"series next to panels",
       "<figure id='f'><panel><series x='t' y='X'/></panel>\n<series x='t' y='X'/></figure>\n",
       {"figs.xml:3:", "<series> next to <panel> elements"}},
      {"nothing to plot", "<figure id='f'/>\n", {"figs.xml:2:", "figure 'f' has nothing to plot"}},
      {"empty panel",
       "<figure id='f'>\n<panel ylabel='y'/></figure>\n",
       {"figs.xml:3:", "figure 'f' panel 1 has nothing to plot"}},
      {"unknown style",
       "<figure id='f'><series x='t' y='X' style='crosses'/></figure>\n",
       {"style=\"crosses\": expected one of line, dashed, dotted, cross, circle, points",
        "did you mean 'cross'"}},
      {"marker style on arrows",
       "<figure id='f'><arrows x='t' y='X' dx='1' dy='0' style='cross'/></figure>\n",
       {"<arrows>: attribute style=\"cross\": expected one of line, dashed, dotted"}},
      {"bad every",
       "<figure id='f'><series x='t' y='X' every='0'/></figure>\n",
       {"every=\"0\": expected an integer >= 1"}},
      {"bad width",
       "<figure id='f'><series x='t' y='X' width='-1'/></figure>\n",
       {"width=\"-1\": expected a positive number"}},
      {"bad colour",
       "<figure id='f'><series x='t' y='X' color='dark_blue'/></figure>\n",
       {"color=\"dark_blue\": expected a gnuplot colour name", "did you mean 'dark-blue'"}},
      {"bad hex colour",
       "<figure id='f'><series x='t' y='X' color='#12345'/></figure>\n",
       {"color=\"#12345\": expected \"#rrggbb\""}},
      {"bad range",
       "<figure id='f' x_range='[0:1]'><series x='t' y='X'/></figure>\n",
       {"x_range=\"[0:1]\": expected \"[a b]\""}},
      {"empty range",
       "<figure id='f' y_range='[1 1]'><series x='t' y='X'/></figure>\n",
       {"y_range=\"[1 1]\": expected \"[a b]\" with numbers a < b"}},
      {"bad aspect",
       "<figure id='f' aspect='square'><series x='t' y='X'/></figure>\n",
       {"aspect=\"square\": expected \"equal\" or \"auto\""}},
      {"bad legend word",
       "<figure id='f' legend='top rigth'><series x='t' y='X'/></figure>\n",
       {"legend=\"top rigth\"", "got 'rigth'", "did you mean 'right'"}},
      {"zero arrow scale",
       "<figure id='f'><arrows x='t' y='X' dx='1' dy='0' scale='0'/></figure>\n",
       {"scale=\"0\": expected a non-zero number"}},
      {"polygon vertex counts differ",
       "<figure id='f'>\n<polygon x='x1 x2 x3' y='y1 y2'/></figure>\n",
       {"figs.xml:3:", "x lists 3 vertices and y lists 2"}},
      {"polygon of one vertex",
       "<figure id='f'><polygon x='x1' y='y1'/></figure>\n",
       {"a polygon needs at least 2 vertices, got 1"}},
      {"duplicate id",
       "<figure id='f'><series x='t' y='X'/></figure>\n"
       "<figure id='f'><series x='t' y='Y'/></figure>\n",
       {"figs.xml:3:", "figure 'f': duplicate id (first declared at figs.xml:2)"}},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string msg = parse_error(c.xml);
    CAPTURE(msg);
    for (const auto& part : c.expected) CHECK_MESSAGE(contains(msg, part), "expected: ", part);
  }
}

// ---- column translation ------------------------------------------------------------------------

TEST_CASE("translate_expression: column names become column(N), everything else is kept") {
  const std::vector<std::string> cols = {"t",    "X",           "Y",       "phi1", "r[1]",
                                         "r[2]", "k1.rate.out", "J[1][2]", "pi"};
  using plot::translate_expression;
  CHECK(translate_expression("X", cols) == "column(2)");
  CHECK(translate_expression("t", cols) == "column(1)");
  CHECK(translate_expression("r[2] - r[1]", cols) == "column(6) - column(5)");
  CHECK(translate_expression("J[1][2]", cols) == "column(8)");
  CHECK(translate_expression("k1.rate.out*2", cols) == "column(7)*2.0");
  CHECK(translate_expression("cos(phi1)", cols) == "cos(column(4))");
  CHECK(translate_expression("atan2(Y, X)", cols) == "atan2(column(3), column(2))");
  CHECK(translate_expression("sqrt(X**2 + Y**2)", cols) ==
        "sqrt(column(2)**2 + column(3)**2)");  // integer exponents stay integers
  CHECK(translate_expression("1/2*X", cols) == "1.0/2.0*column(2)");  // no integer division
  CHECK(translate_expression("1e-3*X + .5 + 2.5E+2", cols) == "1e-3*column(2) + .5 + 2.5E+2");
  CHECK(translate_expression("pi", cols) == "column(9)");  // a column wins over the constant
  CHECK(translate_expression("pi/2", {"t"}) == "pi/2.0");
  CHECK(translate_expression("X > 0 ? X : NaN", cols) == "column(2) > 0.0 ? column(2) : NaN");
}

TEST_CASE("translate_expression: unknown names and unsafe text are rejected") {
  const std::vector<std::string> cols = {"t", "X", "Y", "phi1", "r[1]"};
  using plot::translate_expression;
  CHECK_THROWS_WITH_AS(translate_expression("cos(phi2)", cols),
                       "unknown column 'phi2'; did you mean 'phi1'?", plot::ColumnError);
  CHECK_THROWS_WITH_AS(translate_expression("r[3]", cols),
                       doctest::Contains("unknown column 'r[3]'"), plot::ColumnError);
  CHECK_THROWS_WITH_AS(translate_expression("cos", cols),
                       doctest::Contains("cos is a function: write cos(...)"), plot::ColumnError);
  CHECK_THROWS_WITH_AS(translate_expression("system(X)", cols),
                       doctest::Contains("unknown column 'system'"), plot::ColumnError);
  CHECK_THROWS_WITH_AS(translate_expression("X; print 1", cols),
                       doctest::Contains("character ';' is not allowed"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(translate_expression("`ls`", cols),
                       doctest::Contains("character '`' is not allowed"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(translate_expression("$2", cols), doctest::Contains("character '$'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(translate_expression("cos(X", cols), doctest::Contains("unbalanced '('"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(translate_expression("X)", cols), doctest::Contains("unbalanced ')'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(translate_expression("2X", cols), doctest::Contains("malformed number"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(translate_expression("  ", cols), "empty expression", std::invalid_argument);
}

TEST_CASE("check_columns: every unknown name is reported at its element with the columns") {
  const auto figs =
      plot::parse_figures(*load("<figure id='f'>\n"
                                " <series x='t' y='Yy'/>\n"
                                " <arrows x='X' y='Y' dx='cos(ph)' dy='sin(phi)'/>\n"
                                " <polygon x='x1 x2 x3' y='y1 y2 y3'/>\n"
                                "</figure>\n"));
  const std::vector<std::string> cols = {"t", "X", "Y", "phi", "x1", "y1", "x2", "y2", "y3"};
  try {
    plot::check_columns(figs[0], cols);
    FAIL("no error");
  } catch (const DiagramError& e) {
    const std::string msg = e.what();
    CAPTURE(msg);
    REQUIRE(e.diagnostics().size() == 3);
    CHECK(contains(msg,
                   "figs.xml:3: figure 'f' <series> y=\"Yy\": unknown column 'Yy'; did you "
                   "mean 'Y'"));
    CHECK(contains(msg, "figs.xml:4: figure 'f' <arrows> dx=\"cos(ph)\": unknown column 'ph'"));
    CHECK(contains(msg, "did you mean 'phi'"));
    CHECK(contains(msg,
                   "figs.xml:5: figure 'f' <polygon> x (vertex 3)=\"x3\": unknown column "
                   "'x3'"));
    CHECK(contains(msg, "columns of the run: t, X, Y, phi, x1, y1, x2, y2, y3"));
  }
  CHECK_NOTHROW(plot::check_columns(
      figs[0], {"t", "X", "Y", "Yy", "ph", "phi", "x1", "x2", "x3", "y1", "y2", "y3"}));
}

// ---- rendering ---------------------------------------------------------------------------------

TEST_CASE("render: PNG and SVG of the requested size, and a script that reads columns by number") {
  const fs::path dir = fresh_dir("render");
  const engine::Log log = circle_log();
  const std::string csv = write_csv(dir, log);
  const auto figs = plot::parse_figures(*load(kFig59));
  const plot::Rendered r = plot::render(figs[0], log, csv, (dir / "figures").string());

  CHECK(r.png == (dir / "figures" / "fig_5_9.png").string());
  CHECK(r.svg == (dir / "figures" / "fig_5_9.svg").string());
  CHECK(r.script == (dir / "figures" / "fig_5_9.gp").string());
  CHECK(r.warnings.empty());
  const std::string png = read(r.png);
  REQUIRE(!png.empty());
  CHECK(png_size(png) == std::pair<std::uint32_t, std::uint32_t>{900, 700});
  const std::string svg = read(r.svg);
  CHECK(svg.size() > 1000);
  CHECK((svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0));
  CHECK(contains(svg, "width=\"900\" height=\"700\""));
  CHECK(contains(svg, "</svg>"));
  CHECK(!fs::exists(r.png + ".part"));
  CHECK(!fs::exists(r.svg + ".part"));

  const std::string gp = read(r.script);
  CAPTURE(gp);
  // paths relative to the script's folder: figures/ is beside the CSV
  CHECK(contains(gp, "csv = here('../run.csv')"));
  CHECK(contains(gp, "png_out = here('fig_5_9.png')"));
  CHECK(!contains(gp, dir.string()));
  CHECK(contains(gp, "using (column(2)):(column(3)) with lines lw 3"));              // centre X, Y
  CHECK(contains(gp, "every 20 using (column(11)):(column(12)) with points pt 2"));  // r[1], r[2]
  CHECK(contains(gp,
                 "every 50 using (column(5)):(column(6)):(0.3*(cos(column(4)))):"
                 "(0.3*(sin(column(4)))) with vectors"));
  // the triangle x1 -> x2 -> x3 -> x1 as three edges
  CHECK(contains(gp,
                 "every 100 using (column(5)):(column(6)):((column(7))-(column(5))):"
                 "((column(8))-(column(6))) with vectors nohead"));
  CHECK(contains(gp, "using (column(9)):(column(10)):((column(5))-(column(9))):"));
  CHECK(contains(gp, "set size ratio -1"));
  CHECK(contains(gp, "set xrange [-1.5:1.5]"));
  CHECK(contains(gp, "set yrange [*:2]"));
  CHECK(contains(gp, "set key outside right top"));
  CHECK(contains(gp, "'Fig. 5.9 \u2014 Straight line: paths'.\"\\n\".'{/*0.8 profile: SPEC proposal P-1}'"));
  CHECK(contains(gp, "lc rgb 'dark-blue' title 'wheel 1' noenhanced"));

  // The kept script re-runs on its own and rewrites the images in place.
  fs::remove(r.png);
  CHECK_NOTHROW(plot::run_gnuplot(r.script));
  CHECK(png_size(read(r.png)) == std::pair<std::uint32_t, std::uint32_t>{900, 700});
}

TEST_CASE("gnuplot_script: labels, legend and title text are shown literally") {
  const auto figs = plot::parse_figures(
      *load("<figure id='f' number='5.14' caption='phi_i {C} ^2 @&amp;~ \\ \"q\"' note='P-1_a'"
            " xlabel='s_i [m]' ylabel='φ_i^C [rad]'>"
            "<series x='t' y='X' title='x_1 \"ref\"'/></figure>\n"));
  const std::string gp =
      plot::gnuplot_script(figs[0], {"t", "X"}, {"/data/run.csv", "/out/f.png", "/out/f.svg", "", ""});
  CAPTURE(gp);
  // the enhanced-text title escapes every markup character with one backslash (a single-quoted
  // gnuplot string keeps backslashes as they are); its lines are joined by "\n"
  CHECK(contains(gp,
                 "title 'Fig. 5.14 \u2014 phi\\_i \\{C\\} \\^2 \\@\\&\\~ "
                 "\\\\ \"q\"'.\"\\n\".'{/*0.8 P-1\\_a}' enhanced"));
  // everything else is noenhanced and single-quoted: nothing in it is expanded
  CHECK(contains(gp, "set xlabel 's_i [m]' noenhanced"));
  CHECK(contains(gp, "set ylabel 'φ_i^C [rad]' noenhanced"));
  CHECK(contains(gp, "title 'x_1 \"ref\"' noenhanced"));
  CHECK(contains(gp, "if (!exists(\"csv\")) csv = here('/data/run.csv')"));
  CHECK(contains(gp, "set key above"));  // default placement
  CHECK(!contains(gp, "set table"));     // no pre-pass without aspect="equal"
}

TEST_CASE(
    "render: the generated data selection skips the header and keeps row 0, then every N-th") {
  // The script's data clause `csv skip 1 every N using (column(k))` evaluated by gnuplot itself.
  const fs::path dir = fresh_dir("every");
  const engine::Log log = circle_log();
  const std::string csv = write_csv(dir, log);
  const auto figs = plot::parse_figures(
      *load("<figure id='f'><series x='t' y='X' style='cross' every='50'/></figure>\n"));
  const std::string gp =
      plot::gnuplot_script(figs[0], log.columns, {csv, "/unused.png", "/unused.svg", "", ""});
  const std::string clause = "csv skip 1 every 50 using (column(1)):(column(2))";
  REQUIRE(contains(gp, clause));
  const std::string table = (dir / "table.txt").string();
  const std::string script = (dir / "table.gp").string();
  engine::write_file_atomic(script, "set datafile separator ','\nset table '" + table + "'\nplot " +
                                        clause + " with points\nunset table\n");
  plot::run_gnuplot(script, "csv='" + csv + "'");
  std::istringstream in(read(table));
  std::vector<double> t;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#')
      continue;
    t.push_back(std::stod(line));
  }
  REQUIRE(t.size() == 5);  // rows 0, 50, 100, 150, 200 of 201 (table output has 6 digits)
  for (int k = 0; k < 5; ++k) CHECK(t[k] == doctest::Approx(log.at(50 * k, 0)).epsilon(1e-5));
}

TEST_CASE("render_all: every figure of the diagram, multi-panel included") {
  const fs::path dir = fresh_dir("render_all");
  const engine::Log log = circle_log();
  const std::string csv = write_csv(dir, log);
  const auto d = load(std::string(kFig59) + kFig78);
  const auto rendered = plot::render_all(*d, log, csv, dir.string());
  REQUIRE(rendered.size() == 2);
  CHECK(png_size(read(rendered[0].png)) == std::pair<std::uint32_t, std::uint32_t>{900, 700});
  CHECK(png_size(read(rendered[1].png)) == std::pair<std::uint32_t, std::uint32_t>{800, 900});
  const std::string gp = read(rendered[1].script);
  CHECK(contains(gp, "set multiplot layout 3,1 rowsfirst"));
  CHECK(contains(gp, "set ylabel 'θ [rad]' noenhanced"));
  CHECK(contains(gp, "unset key"));  // panel 2: legend="off"
}

TEST_CASE("render_all: column errors of all figures are reported before anything is drawn") {
  const fs::path dir = fresh_dir("render_all_errors");
  engine::Log log = circle_log();
  const std::string csv = write_csv(dir, log);
  const auto d = load(
      "<figure id='a'>\n<series x='t' y='Z'/></figure>\n"
      "<figure id='b'>\n<series x='tt' y='X'/></figure>\n");
  try {
    plot::render_all(*d, log, csv, dir.string());
    FAIL("no error");
  } catch (const DiagramError& e) {
    CHECK(e.diagnostics().size() == 2);
    CHECK(contains(e.what(), "figs.xml:3: figure 'a' <series> y=\"Z\": unknown column 'Z'"));
    CHECK(contains(e.what(),
                   "figs.xml:5: figure 'b' <series> x=\"tt\": unknown column 'tt'; "
                   "did you mean 't'?"));
  }
  CHECK(!fs::exists(dir / "a.gp"));
  CHECK(!fs::exists(dir / "a.png"));
}

TEST_CASE("render: a gnuplot failure reports gnuplot's message and the script - old images stay") {
  const fs::path dir = fresh_dir("render_failure");
  const engine::Log log = circle_log();
  const std::string csv = write_csv(dir, log);
  const auto good = plot::parse_figures(*load("<figure id='f'><series x='X' y='Y'/></figure>\n"));
  const plot::Rendered first = plot::render(good[0], log, csv, dir.string());
  const std::string before = read(first.png);

  // Valid columns, invalid gnuplot: the error only gnuplot can find.
  const auto bad =
      plot::parse_figures(*load("<figure id='f'><series x='X' y='Y +* X'/></figure>\n"));
  try {
    plot::render(bad[0], log, csv, dir.string());
    FAIL("no error");
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CAPTURE(msg);
    CHECK(contains(msg, "figure 'f' (figs.xml:2): gnuplot failed on '" + first.script + "'"));
    CHECK(contains(msg, "exit status"));
    CHECK(contains(msg, "invalid expression"));  // gnuplot's own words
  }
  CHECK(read(first.png) == before);
  CHECK(!fs::exists(first.png + ".part"));
  CHECK(!fs::exists(first.svg + ".part"));
  CHECK(contains(read(first.script), "Y +* X") == false);
  CHECK(contains(read(first.script), "column(3) +* column(2)"));  // kept for the user to fix
}

TEST_CASE("render: rejects a CSV that does not belong to the log, and an empty log") {
  const fs::path dir = fresh_dir("render_mismatch");
  engine::Log log = circle_log();
  const auto figs = plot::parse_figures(*load("<figure id='f'><series x='X' y='Y'/></figure>\n"));
  engine::Log other = log;
  other.columns[1] = "Xother";
  const std::string csv = write_csv(dir, other);
  CHECK_THROWS_WITH_AS(plot::render(figs[0], log, csv, dir.string()),
                       doctest::Contains("does not match the run's columns"), std::runtime_error);
  CHECK_THROWS_WITH_AS(plot::render(figs[0], log, (dir / "missing.csv").string(), dir.string()),
                       doctest::Contains("cannot read data file"), std::runtime_error);
  engine::Log empty;
  empty.columns = log.columns;
  CHECK_THROWS_WITH_AS(plot::render(figs[0], empty, csv, dir.string()),
                       doctest::Contains("the run logged no rows"), std::runtime_error);
}

TEST_CASE("run_gnuplot: a missing gnuplot binary says what to install") {
  ::setenv("BLOCKSIM_GNUPLOT", "/nonexistent/gnuplot", 1);
  const fs::path dir = fresh_dir("missing_gnuplot");
  std::string msg = "(no error)";
  try {
    plot::run_gnuplot((dir / "x.gp").string());
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  ::unsetenv("BLOCKSIM_GNUPLOT");
  CHECK(contains(msg, "gnuplot not found: install gnuplot-nox"));
}

// ---- run information: parameters in captions, footer, relative paths ---------------------

TEST_CASE("parse_figures: ${a} and {a} in captions, notes, labels and titles take the values used") {
  const std::string body =
      "<param name='a' value='0.464'/><param name='c' value='1'/><param name='kp' value='2*5'/>\n"
      "<figure id='f' caption='helix a = ${a} m, c = {c}' note='gain ${kp}, {C} literal'"
      " xlabel='x {a}' ylabel='y'><series x='t' y='X' title='kp = ${kp}'/></figure>\n";
  auto figs = plot::parse_figures(*load(body));
  REQUIRE(figs.size() == 1);
  CHECK(figs[0].caption == "helix a = 0.464 m, c = 1");
  CHECK(figs[0].note == "gain 10, {C} literal");  // {C} names no parameter: kept
  CHECK(figs[0].panels[0].xlabel == "x 0.464");
  CHECK(std::get<plot::Series>(figs[0].panels[0].items[0]).pen.title == "kp = 10");

  // --set overrides are what the caption shows
  static const engine::Registry registry;
  engine::LoadOptions options;
  options.extra_tags = engine::kDiagramExtraTags;
  options.overrides = {{"a", "0.3"}, {"c", "0.5"}};
  figs = plot::parse_figures(*engine::load_diagram_text(
      "<diagram name='figs'>\n" + body + "</diagram>\n", "figs.xml", registry, options));
  CHECK(figs[0].caption == "helix a = 0.3 m, c = 0.5");

  // the gnuplot title has the value, not an escaped "$\{kp\}"
  const std::string gp =
      plot::gnuplot_script(figs[0], {"t", "X"}, {"run.csv", "f.png", "f.svg", "", ""});
  CHECK(contains(gp, "gain 10"));
  CHECK(!contains(gp, "kp\\\\}"));

  // an unknown ${name} is an error at the figure, with the parameters and a suggestion
  const std::string e = parse_error("<param name='kp' value='1'/>\n<figure id='f' caption='${kq}'>"
                                    "<series x='t' y='X'/></figure>\n");
  CHECK(contains(e, "figs.xml:3"));
  CHECK(contains(e, "\"${kq}\" is not a parameter"));
  CHECK(contains(e, "kp"));
}

TEST_CASE("parse_figures: ${loop.c} shows the value a subsystem instance used (exp_7_3 captions)") {
  // The chapter-7 helix files set c on the <subsystem> element, not as a top-level <param>:
  // the caption must show that value, and a --set of the dotted path.
  const std::string body =
      "<subsystem id='loop'><param name='c' value='0.464'/></subsystem>\n"
      "<figure id='f' caption='Helix c = ${loop.c}' note='{loop.c} and {loop.d} and {x.y}'>"
      "<series x='t' y='X'/></figure>\n";
  auto figs = plot::parse_figures(*load(body));
  REQUIRE(figs.size() == 1);
  CHECK(figs[0].caption == "Helix c = 0.464");
  CHECK(figs[0].note == "0.464 and {loop.d} and {x.y}");  // unknown paths in {} stay literal

  static const engine::Registry registry;
  engine::LoadOptions options;
  options.extra_tags = engine::kDiagramExtraTags;
  options.overrides = {{"loop.c", "1"}};
  figs = plot::parse_figures(*engine::load_diagram_text(
      "<diagram name='figs'>\n" + body + "</diagram>\n", "figs.xml", registry, options));
  CHECK(figs[0].caption == "Helix c = 1");

  // an unknown dotted ${...} is an error that suggests the path
  const std::string e = parse_error(
      "<subsystem id='loop'><param name='c' value='1'/></subsystem>\n"
      "<figure id='f' caption='${loop.cc}'><series x='t' y='X'/></figure>\n");
  CHECK(contains(e, "figs.xml:3"));
  CHECK(contains(e, "\"${loop.cc}\" is not a parameter"));
  CHECK(contains(e, "did you mean 'loop.c'"));
}

TEST_CASE("render: the footer names the run and its overrides, the script runs from anywhere") {
  CHECK(plot::footer_text({}) == "");
  CHECK(plot::footer_text({"exp_x", {}}) == "run exp_x \u00b7 parameters as in the file");
  CHECK(plot::footer_text({"exp_x-a0.3", {{"a", "0.3"}, {"c", "0.5"}}}) ==
        "run exp_x-a0.3 \u00b7 --set a=0.3 c=0.5");

  const fs::path dir = fresh_dir("footer");
  const engine::Log log = circle_log();
  const std::string csv = write_csv(dir, log);
  const auto figs = plot::parse_figures(*load(kFig59));
  const plot::Rendered r = plot::render(figs[0], log, csv, (dir / "figures" / "run").string(),
                                        {"run", {{"a", "0.3"}}});
  const std::string gp = read(r.script);
  CHECK(contains(gp, "set label 1001 'run run \u00b7 --set a=0.3' at screen"));
  CHECK(contains(gp, "csv = here('../../run.csv')"));

  // Move the whole tree: the script still finds its CSV and rewrites its own images.
  const fs::path moved = fresh_dir("footer_moved");
  fs::rename(dir, moved);
  const std::string script = (moved / "figures" / "run" / "fig_5_9.gp").string();
  fs::remove(moved / "figures" / "run" / "fig_5_9.png");
  CHECK_NOTHROW(plot::run_gnuplot(script));
  CHECK(png_size(read((moved / "figures" / "run" / "fig_5_9.png").string())) ==
        std::pair<std::uint32_t, std::uint32_t>{900, 700});
}

TEST_CASE("overlay_script: one line per (run, column), the columns by number, colour per run") {
  const fs::path dir = fresh_dir("overlay");
  engine::write_file_atomic((dir / "a.csv").string(), "t,l1,l1_ref\n0,1,2\n1,2,3\n");
  engine::write_file_atomic((dir / "b.csv").string(), "t,x,l1_ref,l1\n0,1,2,3\n1,2,3,4\n");
  plot::Overlay o;
  o.csvs = {(dir / "a.csv").string(), (dir / "b.csv").string()};
  o.ys = {"l1", "l1_ref"};
  const std::string gp = plot::overlay_script(o, "/out.png");
  CAPTURE(gp);
  // a.csv: l1 is column 2, l1_ref 3; b.csv: l1 is column 4, l1_ref 3
  CHECK(contains(gp, "a.csv' skip 1 using 1:2 with lines lw 1.5 dt solid lc rgb '#0072bd' title 'a: l1'"));
  CHECK(contains(gp, "a.csv' skip 1 using 1:3 with lines lw 1.5 dt 2 lc rgb '#0072bd' title 'a: l1_ref'"));
  CHECK(contains(gp, "b.csv' skip 1 using 1:4 with lines lw 1.5 dt solid lc rgb '#d95319' title 'b: l1'"));
  CHECK(contains(gp, "b.csv' skip 1 using 1:3 with lines lw 1.5 dt 2 lc rgb '#d95319'"));
  CHECK(contains(gp, "set terminal pngcairo size 900,600"));
  o.ys = {"l2"};
  CHECK_THROWS_WITH_AS(plot::overlay_script(o, "/out.png"),
                       doctest::Contains("has no column 'l2'"), std::runtime_error);
}
