#include "plot/bode.h"

#include <sstream>
#include <stdexcept>

#include "engine/infra/quoting.h"
#include "engine/output/output.h"
#include "plot/style.h"

namespace plot {

namespace {

// One panel's plot command: every curve's `column` against w.
std::string plot_command(const BodeFigure& fig, bool magnitude) {
  std::string s;
  for (std::size_t i = 0; i < fig.curves.size(); ++i) {
    const BodeCurve& c = fig.curves[i];
    s += (i == 0 ? "  plot " : ", \\\n       ");
    s += "csv skip 1 using 1:" + std::to_string(magnitude ? c.mag_column : c.phase_column) +
         " with lines lw 1.5 dt solid lc rgb " + engine::gnuplot_text(kCycle[i % kCycle.size()]) +
         " " + (c.title.empty() ? "notitle" : "title " + engine::gnuplot_text(c.title) + " noenhanced");
  }
  return s + "\n";
}

std::string vertical(int tag, double w, const char* dash) {
  return "  set arrow " + std::to_string(tag) + " from " + engine::format_double(w) + ", graph 0 to " + engine::format_double(w) +
         ", graph 1 nohead back lw 1 " + dash + " lc rgb '#707070'\n";
}

}  // namespace

std::string bode_script(const BodeFigure& fig, const ScriptPaths& paths) {
  const std::string id = engine::gnuplot_comment(fig.id);
  std::ostringstream s;
  s << "# Bode plot" << (fig.title.empty() ? "" : ": " + engine::gnuplot_comment(fig.title)) << "\n"
    << "# Written by blocksim bode. Edit and re-run:\n"
    << "#   gnuplot " << id << ".gp                              (rewrites the PNG and SVG)\n"
    << "#   gnuplot -e \"csv='other.bode.csv'\" " << id << ".gp   (same columns, another CSV)\n"
    << "# Data columns are addressed by number: ";
  for (std::size_t i = 0; i < fig.columns.size(); ++i)
    s << (i ? ", " : "") << i + 1 << " " << engine::gnuplot_comment(fig.columns[i]);
  s << "\n\n"
    << script_preamble(paths)
    << "set logscale x 10\n"
    << "set format x '10^{%T}'\n"
    << "set mxtics 10\n"
    << "set grid back xtics mxtics ytics lt 1 lc rgb '#e0e0e0' lw 1, lt 1 lc rgb '#f0f0f0' lw 1\n"
    << "set border lw 1\n"
    << "set lmargin 11\n"
    << "set offsets 0, 0, graph 0.05, graph 0.05\n";

  std::string body;
  if (!fig.title.empty()) body = engine::gnuplot_enhanced_body(fig.title);
  if (!fig.note.empty())
    body += (body.empty() ? "" : "\n") + ("{/*0.8 " + engine::gnuplot_enhanced_body(fig.note) + "}");
  if (!paths.footer.empty()) body = "{/*0.7 \\ }\n" + body;
  const std::string title =
      body.empty() ? "" : " title " + engine::gnuplot_lines(body) + " enhanced font ',13'";

  const std::string size = std::to_string(fig.width) + "," + std::to_string(fig.height);
  const bool titled = !fig.curves.empty() && !fig.curves.front().title.empty();
  s << two_pass_terminals(size)
    << "  set multiplot layout 2,1 rowsfirst" << title << "\n"
    << (titled ? "  set key default\n  set key above Left reverse noenhanced samplen 2.5 spacing 1.1\n"
               : "  unset key\n");
  if (!paths.footer.empty())
    s << "  set label 1001 " << engine::gnuplot_text(paths.footer)
      << " at screen 0.995, screen 0.99 right front font ',8' tc rgb '#707070' noenhanced\n";
  // magnitude
  s << "\n  # magnitude\n  unset xlabel\n  set ylabel 'magnitude [dB]' noenhanced\n";
  if (fig.loop) s << "  set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead back lw 1 lc rgb '#707070'\n";
  if (fig.gain_crossover) s << vertical(2, *fig.gain_crossover, "dt 2");
  if (fig.nyquist) s << vertical(3, *fig.nyquist, "dt 3");
  s << plot_command(fig, true) << "  unset arrow\n";
  if (!paths.footer.empty()) s << "  unset label 1001\n";
  // phase
  s << "\n  # phase\n  unset key\n  set xlabel '\xcf\x89 [rad/s]' noenhanced\n"
    << "  set ylabel 'phase [deg]' noenhanced\n";
  if (fig.loop) s << "  set arrow 1 from graph 0, first -180 to graph 1, first -180 nohead back lw 1 lc rgb '#707070'\n";
  if (fig.phase_crossover) s << vertical(2, *fig.phase_crossover, "dt 2");
  if (fig.nyquist) s << vertical(3, *fig.nyquist, "dt 3");
  s << plot_command(fig, false) << "  unset arrow\n"
    << "\n  unset multiplot\n"
    << "  unset output\n"
    << "}\n";
  return s.str();
}

Rendered render_bode(const BodeFigure& fig, const std::string& csv_path, const std::string& dir,
                     const RunInfo& run) {
  return render_script("the Bode figure '" + fig.id + "'", fig.id, csv_path, dir, "", run,
                       [&](const ScriptPaths& paths) { return bode_script(fig, paths); });
}

}  // namespace plot
