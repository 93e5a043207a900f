#include "plot/overlay.h"
#include "engine/infra/suggest.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/output/output.h"
#include "engine/infra/quoting.h"
#include "engine/infra/text.h"
#include "plot/gnuplot.h"

namespace plot {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kOverlayCycle = {"#0072bd", "#d95319", "#edb120", "#7e2f8e",
                                                "#77ac30", "#4dbeee", "#a2142f", "#404040"};
const std::vector<std::string> kDash = {"dt solid", "dt 2", "dt 3", "dt 4"};

std::vector<std::string> header(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("plot: cannot read '" + engine::visible_controls(path) + "'");
  std::string line;
  std::getline(in, line);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cols;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  return cols;
}

int column(const std::vector<std::string>& cols, const std::string& name, const std::string& file,
           const char* flag) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return static_cast<int>(i) + 1;
  std::string msg = "plot: '" + file + "' has no column '" + name + "'";
  // A vector or matrix signal is logged as NAME[1], NAME[2], ... (NAME[r][c]): name one element.
  std::vector<std::string> elements;
  for (const auto& c : cols)
    if (c.size() > name.size() + 1 && c.compare(0, name.size(), name) == 0 &&
        c[name.size()] == '[')
      elements.push_back(c);
  if (!elements.empty())
    throw std::runtime_error(msg + "; '" + name + "' is logged per element: give one, e.g. " +
                             flag + " " + elements.front() + " (its columns: " +
                             engine::text::list(elements, 12) + ")");
  const auto near = engine::closest_names(name, cols, 3, 2);
  if (!near.empty()) msg += "; " + engine::did_you_mean(near);
  throw std::runtime_error(msg + " (columns: " + engine::text::list(cols, 40) + ")");
}

}  // namespace

std::string overlay_script(const Overlay& o, const std::string& out) {
  if (o.csvs.empty()) throw std::runtime_error("plot: no CSV file given");
  if (o.ys.empty()) throw std::runtime_error("plot: no --y column given");
  if (!o.labels.empty() && o.labels.size() != o.csvs.size())
    throw std::runtime_error("plot: " + std::to_string(o.labels.size()) + " --label for " +
                             std::to_string(o.csvs.size()) + " CSV files; give one per file");
  // The terminal follows the image's name; a temporary name (engine::part_path: "<out>.<pid>-
  // <n>.part", or "<out>.part") is read as the name it stands for.
  std::string named = out;
  if (named.size() > 5 && named.compare(named.size() - 5, 5, ".part") == 0) {
    named.resize(named.size() - 5);
    const auto dot = named.find_last_of('.');
    if (dot != std::string::npos && dot + 1 < named.size() &&
        named.find_first_not_of("0123456789-", dot + 1) == std::string::npos)
      named.resize(dot);
  }
  const bool svg = fs::path(named).extension() == ".svg";
  const std::string xlabel = o.xlabel.value_or(o.x);
  const std::string ylabel = o.ylabel.value_or(o.ys.size() == 1 ? o.ys[0] : "");
  std::ostringstream s;
  s << "set encoding utf8\nset datafile separator ','\n"
    << "set grid back lt 1 lc rgb '#e0e0e0' lw 1\nset border lw 1\n"
    << (svg ? "set terminal svg size " : "set terminal pngcairo size ") << o.width << ","
    << o.height << (svg ? " font 'sans-serif,11' background rgb 'white'\n" : " font 'sans,11'\n")
    << "set output " << engine::gnuplot_path(out, "plot: -o") << "\n"
    << "set key above Left reverse noenhanced samplen 2.5 spacing 1.1\n"
    << "set offsets 0, 0, graph 0.05, graph 0.05\n";
  if (!xlabel.empty()) s << "set xlabel " << engine::gnuplot_text(xlabel) << " noenhanced\n";
  if (!o.title.empty()) s << "set title " << engine::gnuplot_text(o.title) << " noenhanced\n";
  if (!ylabel.empty()) s << "set ylabel " << engine::gnuplot_text(ylabel) << " noenhanced\n";
  std::string plot;
  for (std::size_t f = 0; f < o.csvs.size(); ++f) {
    const std::string csv = engine::gnuplot_path(o.csvs[f], "plot: CSV file");
    const auto cols = header(o.csvs[f]);
    const int xc = column(cols, o.x, o.csvs[f], "--x");
    const std::string label =
        o.labels.empty() ? fs::path(o.csvs[f]).stem().string() : o.labels[f];
    for (std::size_t k = 0; k < o.ys.size(); ++k) {
      const int yc = column(cols, o.ys[k], o.csvs[f], "--y");
      plot += std::string(plot.empty() ? "plot " : ", \\\n     ") + csv + " skip 1 using " +
              std::to_string(xc) + ":" + std::to_string(yc) + " with lines lw 1.5 " +
              kDash[k % kDash.size()] + " lc rgb '" + kOverlayCycle[f % kOverlayCycle.size()] +
              "' title " + engine::gnuplot_text(label + ": " + o.ys[k]) + " noenhanced";
    }
  }
  s << plot << "\nunset output\n";
  return s.str();
}

void render_overlay(const Overlay& o, const std::string& out) {
  const std::string ext = fs::path(out).extension().string();
  if (ext != ".png" && ext != ".svg")
    throw std::runtime_error("plot: -o '" + engine::visible_controls(out) +
                             "': use a .png or .svg file name");
  engine::gnuplot_path(out, "plot: -o");  // refused before anything is written
  // Temporary names unique to this process: two plots of the same name at once do not mix.
  const std::string part = engine::part_path(out), script = engine::part_path(out + ".gp");
  engine::write_file_atomic(script, overlay_script(o, part));
  try {
    run_gnuplot(script);
    std::error_code ec;
    if (fs::file_size(part, ec) == 0 || ec) throw std::runtime_error("gnuplot wrote no image");
    fs::rename(part, out);
  } catch (...) {
    std::error_code ec;
    fs::remove(part, ec);
    fs::remove(script, ec);
    throw;
  }
  std::error_code ec;
  fs::remove(script, ec);
}

}  // namespace plot
