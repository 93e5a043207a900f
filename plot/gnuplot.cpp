#include "plot/gnuplot.h"
#include "plot/style.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/output/output.h"
#include "engine/infra/quoting.h"

extern char** environ;

namespace plot {

namespace fs = std::filesystem;

namespace {


constexpr double kSeriesWidth = 1.5;
constexpr double kMarkerWidth = 1.2;
constexpr double kArrowsWidth = 1.0;
constexpr double kPolygonWidth = 1.0;
constexpr double kPointSize = 1.2;
constexpr double kDotSize = 0.5;
constexpr const char* kDefaultLegend = "above";
constexpr const char* kDefaultEqualLegend = "outside right top";  // a path leaves room beside it

std::string num(double v) {
  return engine::format_double(v);
}

std::string range(const Range& r) {
  return "[" + (r.lo ? num(*r.lo) : std::string("*")) + ":" +
         (r.hi ? num(*r.hi) : std::string("*")) + "]";
}

std::string every(int n) {
  return n > 1 ? " every " + std::to_string(n) : std::string();
}

std::string dash(Style s) {
  switch (s) {
    case Style::kDashed:
      return "dt 2";
    case Style::kDotted:
      return "dt 3";
    default:
      return "dt solid";
  }
}

std::string title(const std::string& t) {
  return t.empty() ? std::string("notitle") : "title " + engine::gnuplot_text(t) + " noenhanced";
}

class ClauseWriter {
 public:
  explicit ClauseWriter(const std::vector<std::string>& columns) : columns_(columns) {}

  std::vector<std::string> clauses(const Panel& p) {
    std::vector<std::string> out;
    next_color_ = 0;
    for (const Item& item : p.items) {
      if (const auto* s = std::get_if<Series>(&item))
        out.push_back(series(*s));
      if (const auto* a = std::get_if<Arrows>(&item))
        out.push_back(arrows(*a));
      if (const auto* g = std::get_if<Polygon>(&item))
        for (auto& c : polygon(*g)) out.push_back(std::move(c));
    }
    return out;
  }

 private:
  std::string e(const std::string& expr) const {
    return "(" + translate_expression(expr, columns_) + ")";
  }
  std::string color(const Pen& pen) {
    const std::string c = pen.color.empty() ? kCycle[next_color_++ % kCycle.size()] : pen.color;
    return "lc rgb " + engine::gnuplot_text(c);
  }
  static std::string source(const Pen& pen) { return "csv skip 1" + every(pen.every); }

  std::string series(const Series& s) {
    std::string c = source(s.pen) + " using " + e(s.x) + ":" + e(s.y);
    const Style st = s.pen.style;
    if (st == Style::kLine || st == Style::kDashed || st == Style::kDotted) {
      c += " with lines lw " + num(s.pen.width.value_or(kSeriesWidth)) + " " + dash(st);
    } else {
      const int pt = st == Style::kCross ? 2 : st == Style::kCircle ? 6 : 7;
      const double ps = s.point_size.value_or(st == Style::kPoints ? kDotSize : kPointSize);
      c += " with points pt " + std::to_string(pt) + " ps " + num(ps) + " lw " +
           num(s.pen.width.value_or(kMarkerWidth));
    }
    return c + " " + color(s.pen) + " " + title(s.pen.title);
  }

  std::string arrows(const Arrows& a) {
    const std::string k = num(a.scale);
    return source(a.pen) + " using " + e(a.x) + ":" + e(a.y) + ":(" + k + "*" + e(a.dx) + "):(" +
           k + "*" + e(a.dy) + ") with vectors head filled size screen 0.012,20 lw " +
           num(a.pen.width.value_or(kArrowsWidth)) + " " + dash(a.pen.style) + " " + color(a.pen) +
           " " + title(a.pen.title);
  }

  // One `with vectors nohead` clause per edge: every vertex may be an expression, and the
  // script keeps reading the CSV (re-running it on another run's data redraws the polygons).
  std::vector<std::string> polygon(const Polygon& g) {
    const std::string col = color(g.pen);
    const std::size_t n = g.x.size();
    const std::size_t edges = n >= 3 ? n : n - 1;
    std::vector<std::string> out;
    for (std::size_t i = 0; i < edges; ++i) {
      const std::size_t j = (i + 1) % n;
      const std::string x0 = e(g.x[i]), y0 = e(g.y[i]), x1 = e(g.x[j]), y1 = e(g.y[j]);
      out.push_back(source(g.pen) + " using " + x0 + ":" + y0 + ":(" + x1 + "-" + x0 + "):(" + y1 +
                    "-" + y0 + ") with vectors nohead lw " +
                    num(g.pen.width.value_or(kPolygonWidth)) + " " + dash(g.pen.style) + " " + col +
                    " " + (i == 0 ? title(g.pen.title) : std::string("notitle")));
    }
    return out;
  }

  const std::vector<std::string>& columns_;
  std::size_t next_color_ = 0;
};

// `run_strip`: a first, small empty line that reserves room for the run line (the footer label
// drawn in the top-right corner), so that it never meets a legend, a label or the data.
std::string multiplot_title(const Figure& f, bool run_strip) {
  const std::string t = f.title();
  std::string body = engine::gnuplot_enhanced_body(t);
  if (!f.note.empty())
    body += (t.empty() ? "" : "\n") + ("{/*0.8 " + engine::gnuplot_enhanced_body(f.note) + "}");
  if (run_strip)
    body = "{/*0.7 \\ }\n" + body;
  if (body.empty())
    return "";
  return " title " + engine::gnuplot_lines(body) + " enhanced font ',13'";
}

std::string read_first_line(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot read data file '" + path + "': " + std::strerror(errno));
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r')
    line.pop_back();
  return line;
}

std::string gnuplot_program() {
  const char* env = std::getenv("BLOCKSIM_GNUPLOT");
  return env && *env ? env : "gnuplot";
}

void remove_quietly(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
}

}  // namespace

std::string gnuplot_script(const Figure& fig, const std::vector<std::string>& columns,
                           const ScriptPaths& paths) {
  check_columns(fig, columns);
  const std::string id = engine::gnuplot_comment(fig.id);
  std::ostringstream s;
  s << "# " << engine::gnuplot_comment(fig.title().empty() ? fig.id : fig.title()) << "\n"
    << "# Figure '" << id << "'"
    << (paths.origin.empty() ? "" : " declared at " + engine::gnuplot_comment(paths.origin))
    << ", written by blocksim. Edit and re-run:\n"
    << "#   gnuplot " << id << ".gp                        (rewrites the PNG and SVG)\n"
    << "#   gnuplot -e \"csv='other.csv'\" " << id << ".gp   (same figure, another run)\n"
    << "# Data columns are addressed by number: ";
  for (std::size_t i = 0; i < columns.size(); ++i)
    s << (i ? ", " : "") << i + 1 << " " << engine::gnuplot_comment(columns[i]);
  s << "\n\n"
    << script_preamble(paths)
    << "set grid back lt 1 lc rgb '#e0e0e0' lw 1\n"
    << "set border lw 1\n";

  // Per panel: its settings and plot command, written once for the pre-pass and once per
  // terminal.
  ClauseWriter writer(columns);
  const bool grid = fig.panels.size() > 1;
  std::vector<std::string> settings, plots;
  for (const Panel& p : fig.panels) {
    std::ostringstream c;
    c << (p.xlabel.empty() ? "unset xlabel" : "set xlabel " + engine::gnuplot_text(p.xlabel) + " noenhanced")
      << "\n"
      << (p.ylabel.empty() ? "unset ylabel" : "set ylabel " + engine::gnuplot_text(p.ylabel) + " noenhanced")
      << "\n"
      << "set xrange " << range(p.x_range) << "\n"
      << "set yrange " << range(p.y_range) << "\n"
      << (p.aspect_equal ? "set size ratio -1\n" : "set size noratio\n")
      // an automatic y range gets 5 % headroom, so that markers on the extremes (a constant
      // reference, say) are not drawn on the border
      << (!p.aspect_equal && !p.y_range.lo && !p.y_range.hi
              ? "set offsets 0, 0, graph 0.05, graph 0.05\n"
              : "set offsets 0, 0, 0, 0\n")
      // stacked panels share a fixed left margin so that their y axes line up
      << (grid ? "set lmargin 11\n" : "set lmargin\n");
    const bool titled = std::any_of(p.items.begin(), p.items.end(), [](const Item& item) {
      return !std::visit([](const auto& i) { return i.pen.title; }, item).empty();
    });
    const std::string placement = !p.legend.empty() ? p.legend
                                  : p.aspect_equal  ? kDefaultEqualLegend
                                                    : kDefaultLegend;
    if (p.legend == "off" || !titled)
      c << "unset key\n";
    else
      c << "set key default\nset key " << placement
        << " Left reverse noenhanced samplen 2.5 spacing 1.1\n";
    settings.push_back(c.str());
    std::string plot;
    const auto clauses = writer.clauses(p);
    for (std::size_t k = 0; k < clauses.size(); ++k)
      plot += (k == 0 ? "plot " : ", \\\n     ") + clauses[k];
    plots.push_back(plot + "\n");
  }
  auto indented = [](const std::string& text, const std::string& pad) {
    std::string out = pad;
    for (std::size_t i = 0; i < text.size(); ++i) {
      out += text[i];
      if (text[i] == '\n' && i + 1 < text.size())
        out += pad;
    }
    return out;
  };

  // With aspect="equal" both axes get one tic step, chosen from the longer side: gnuplot's own
  // choice depends on the span only and crowds the labels of the short side of a long path.
  bool any_equal = false;
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    if (!fig.panels[i].aspect_equal)
      continue;
    if (!any_equal) {
      s << "\n# Pre-pass (no output): ranges of the equal-aspect panels, for a common tic step.\n"
        << "tic_step(span) = span > 0 ? (tic_m = 10.0**floor(log10(span / 6.0)), "
           "tic_f = span / 6.0 / tic_m, (tic_f < 1.5 ? 1 : tic_f < 3.5 ? 2 : tic_f < 7.5 ? 5 "
           ": 10) * tic_m) : 1\n"
        << "set table $tic_discard\n";
      any_equal = true;
    }
    const std::string step = "tic_step_" + std::to_string(i + 1);
    s << settings[i] << plots[i] << step
      << " = tic_step(GPVAL_X_MAX - GPVAL_X_MIN > GPVAL_Y_MAX - GPVAL_Y_MIN ? "
         "GPVAL_X_MAX - GPVAL_X_MIN : GPVAL_Y_MAX - GPVAL_Y_MIN)\n";
  }
  if (any_equal)
    s << "unset table\nundefine $tic_discard\n";

  const std::string size = std::to_string(fig.width) + "," + std::to_string(fig.height);
  s << two_pass_terminals(size)
    << "  set multiplot layout " << fig.rows << "," << fig.cols << " rowsfirst"
    << multiplot_title(fig, !paths.footer.empty()) << "\n";
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    const Panel& p = fig.panels[i];
    s << "\n  # panel " << i + 1 << (p.loc.known() ? " (" + engine::gnuplot_comment(p.loc.str()) + ")" : "")
      << "\n"
      << indented(settings[i], "  ");
    if (p.aspect_equal) {
      const std::string step = "tic_step_" + std::to_string(i + 1);
      s << "  set xtics " << step << "\n  set ytics " << step << "\n";
    } else {
      s << "  set xtics autofreq\n  set ytics autofreq\n";
    }
    if (i == 0 && !paths.footer.empty())
      s << "  set label 1001 " << engine::gnuplot_text(paths.footer)
        << " at screen 0.995, screen 0.99 right front font ',8' tc rgb '#707070' noenhanced\n";
    s << indented(plots[i], "  ");
    if (i == 0 && !paths.footer.empty())
      s << "  unset label 1001\n";
  }
  s << "\n  unset multiplot\n"
    << "  unset output\n"
    << "}\n";
  return s.str();
}

std::string run_gnuplot(const std::string& script, const std::string& commands) {
  const std::string program = gnuplot_program();
  std::string log_path = (fs::temp_directory_path() / "blocksim-gnuplot-XXXXXX").string();
  const int fd = mkstemp(log_path.data());
  if (fd < 0)
    throw std::runtime_error("cannot create a temporary file for gnuplot's messages: " +
                             std::string(std::strerror(errno)));

  std::vector<std::string> args = {program};
  if (!commands.empty()) {
    args.push_back("-e");
    args.push_back(commands);
  }
  args.push_back(script);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fd, 1);
  posix_spawn_file_actions_adddup2(&actions, fd, 2);
  posix_spawn_file_actions_addclose(&actions, fd);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fd);

  auto messages = [&] {
    std::ifstream in(log_path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    remove_quietly(log_path);
    return text.str();
  };
  if (rc != 0) {
    messages();
    if (rc == ENOENT)
      throw std::runtime_error("gnuplot not found: install gnuplot-nox (looked for '" + program +
                               "' on PATH; set BLOCKSIM_GNUPLOT to use another program)");
    throw std::runtime_error("cannot start '" + program + "': " + std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      messages();
      throw std::runtime_error("waiting for gnuplot failed: " + std::string(std::strerror(errno)));
    }
  }
  const std::string text = messages();
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return text;
  const std::string how = WIFEXITED(status)
                              ? "exit status " + std::to_string(WEXITSTATUS(status))
                              : "killed by signal " + std::to_string(WTERMSIG(status));
  throw std::runtime_error("gnuplot failed on '" + script + "' (" + how + "):\n" +
                           (text.empty() ? std::string("(no message)") : text));
}

std::string footer_text(const RunInfo& run) {
  if (run.name.empty())
    return "";
  std::string s = "run " + run.name + " \u00b7 ";
  if (run.overrides.empty())
    return s + "parameters as in the file";
  s += "--set";
  for (const auto& [k, v] : run.overrides) s += " " + k + "=" + v;
  return s;
}

Rendered render(const Figure& fig, const engine::Log& log, const std::string& csv_path,
                const std::string& dir, const RunInfo& run) {
  const std::string what =
      "figure '" + fig.id + "'" + (fig.loc.known() ? " (" + fig.loc.str() + ")" : "");
  if (log.rows() == 0)
    throw std::runtime_error(what + ": the run logged no rows; nothing to plot");
  const fs::path csv = fs::absolute(csv_path).lexically_normal();
  std::string header;
  for (int c = 0; c < log.cols(); ++c) header += (c ? "," : "") + log.columns[c];
  const std::string found = read_first_line(csv.string());
  if (found != header)
    throw std::runtime_error(what + ": the header of '" + csv.string() +
                             "' does not match the run's columns (expected \"" +
                             header.substr(0, 200) + "\", found \"" + found.substr(0, 200) + "\")");

  return render_script(what, fig.id, csv.string(), dir, fig.loc.str(), run,
                       [&](const ScriptPaths& paths) {
                         return gnuplot_script(fig, log.columns, paths);
                       });
}

std::string script_preamble(const ScriptPaths& paths) {
  std::ostringstream s;
  s << "# Relative paths are relative to this script's folder (found from ARG0).\n"
    << "script_dir = ''\n"
    << "if (exists(\"ARG0\")) { do for [k = strlen(ARG0):1:-1] { "
       "if (script_dir eq '' && ARG0[k:k] eq '/') { script_dir = ARG0[1:k] } } }\n"
    << "here(p) = p[1:1] eq '/' ? p : script_dir.p\n"
    << "if (!exists(\"csv\")) csv = here(" << engine::gnuplot_path(paths.csv, "data file") << ")\n"
    << "if (!exists(\"png_out\")) png_out = here(" << engine::gnuplot_path(paths.png, "image") << ")\n"
    << "if (!exists(\"svg_out\")) svg_out = here(" << engine::gnuplot_path(paths.svg, "image") << ")\n\n"
    << "set encoding utf8\n"
    << "set datafile separator ','\n";
  return s.str();
}

std::string two_pass_terminals(const std::string& size) {
  std::ostringstream s;
  s << "\ndo for [pass = 1:2] {\n"
    << "  if (pass == 1) {\n"
    << "    set terminal pngcairo size " << size << " enhanced font '" << kPngFont << "'\n"
    << "    set output png_out\n"
    << "  } else {\n"
    << "    set terminal svg size " << size << " enhanced font '" << kSvgFont
    << "' background rgb 'white'\n"
    << "    set output svg_out\n"
    << "  }\n";
  return s.str();
}

Rendered render_script(const std::string& what, const std::string& id,
                       const std::string& csv_path, const std::string& dir,
                       const std::string& source, const RunInfo& run,
                       const std::function<std::string(const ScriptPaths&)>& make_script) {
  const fs::path here = fs::absolute(dir).lexically_normal();
  const fs::path csv = fs::absolute(csv_path).lexically_normal();
  Rendered r;
  r.script = (here / (id + ".gp")).string();
  r.png = (here / (id + ".png")).string();
  r.svg = (here / (id + ".svg")).string();
  const ScriptPaths paths{fs::relative(csv, here).string(), id + ".png", id + ".svg", source,
                          footer_text(run)};
  const std::string png_part = engine::part_path(r.png), svg_part = engine::part_path(r.svg);
  std::string script, commands;
  try {  // a path gnuplot could not take (a control character in it) is refused here
    script = make_script(paths);
    commands = "png_out=" + engine::gnuplot_path(png_part, "image") +
               "; svg_out=" + engine::gnuplot_path(svg_part, "image");
  } catch (const engine::QuotingError& e) {
    throw std::runtime_error(what + ": " + e.what());
  }
  fs::create_directories(here);
  engine::write_file_atomic(r.script, script);

  try {
    r.warnings = run_gnuplot(r.script, commands);
    for (const auto& part : {png_part, svg_part}) {
      std::error_code ec;
      if (fs::file_size(part, ec) == 0 || ec)
        throw std::runtime_error("gnuplot wrote no image '" + part + "' from '" + r.script + "'");
    }
    fs::rename(png_part, r.png);
    fs::rename(svg_part, r.svg);
  } catch (const std::exception& e) {
    remove_quietly(png_part);
    remove_quietly(svg_part);
    throw std::runtime_error(what + ": " + e.what());
  }
  return r;
}

std::vector<std::string> logged_columns(const engine::CompiledDiagram& cd) {
  std::vector<std::string> columns = {"t"};
  for (const auto& ls : cd.logs)
    columns.insert(columns.end(), ls.columns.begin(), ls.columns.end());
  return columns;
}

std::vector<Figure> check_figures(const engine::Diagram& d,
                                  const std::vector<std::string>& columns) {
  std::vector<Figure> figures = parse_figures(d);
  std::vector<engine::Diagnostic> problems;
  for (const Figure& f : figures) {
    try {
      check_columns(f, columns);
    } catch (const engine::DiagramError& e) {
      problems.insert(problems.end(), e.diagnostics().begin(), e.diagnostics().end());
    }
  }
  if (!problems.empty())
    throw engine::DiagramError(problems);
  return figures;
}

std::vector<Rendered> render_all(const engine::Diagram& d, const engine::Log& log,
                                 const std::string& csv_path, const std::string& dir,
                                 const RunInfo& run) {
  std::vector<Rendered> out;
  for (const Figure& f : check_figures(d, log.columns))
    out.push_back(render(f, log, csv_path, dir, run));
  return out;
}

}  // namespace plot
