#pragma once
/// Render figures (plot/figure.h) with gnuplot, from the CSV a run wrote.
///
/// For a figure with id ID, render() writes into DIR:
///   ID.gp    the gnuplot script, kept so the user can edit and re-run it:
///              gnuplot ID.gp                        rewrites ID.png and ID.svg
///              gnuplot -e "csv='other.csv'" ID.gp   the same figure from another run's CSV
///   ID.png   pngcairo, exactly the figure's size in pixels
///   ID.svg   svg, same size and content
/// The script reads the data from the CSV (its path relative to the script), skipping its header
/// row and addressing columns by number (column(N)), so it does not depend on gnuplot's header
/// parsing. Images are rendered to "ID.png.part"/"ID.svg.part" and renamed only when gnuplot
/// succeeded: a reader never sees a half-written image, and a failure leaves the old images.
///
/// gnuplot (>= 5.2, with the pngcairo and svg terminals: Debian package gnuplot-nox) is found
/// on PATH, or taken from the environment variable BLOCKSIM_GNUPLOT when set.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/running/simulation.h"
#include "plot/figure.h"

namespace plot {

/// Files written for one figure (absolute paths), and what gnuplot printed while succeeding
/// (warnings such as "Skipping data file with no valid points"; empty when quiet).
struct Rendered {
  std::string png, svg, script;
  std::string warnings;
};

/// Paths a script reads and writes (defaults of its `csv`, `png_out`, `svg_out` variables).
/// A relative path is relative to the script's own folder (the script finds it from ARG0), so a
/// results tree can be moved or copied whole; an absolute path is used as it is.
struct ScriptPaths {
  std::string csv, png, svg;
  std::string origin;  ///< where the figure was declared, for the script's header comment
  std::string footer;  ///< small grey run line in the image's top-right corner, in a strip
                       ///< reserved above the title; "" = none
};

/// The run a figure belongs to: its name (the result files' base name) and its --set overrides.
struct RunInfo {
  std::string name;
  std::vector<std::pair<std::string, std::string>> overrides;
};

/// "run exp_5_4_1 · --set a=0.3 c=0.5" or "run exp_5_4_1 · parameters as in the file";
/// "" for an unnamed run.
std::string footer_text(const RunInfo& run);

/// The gnuplot script of `fig`; every text in it goes through engine/infra/quoting.h (shown
/// literally, never expanded by gnuplot). Throws engine::DiagramError (via check_columns) when
/// an expression names a column that is not in `columns`, engine::QuotingError when a path
/// holds a control character.
std::string gnuplot_script(const Figure& fig, const std::vector<std::string>& columns,
                           const ScriptPaths& paths);

/// Run gnuplot on a script; `commands` run first (`gnuplot -e "<commands>" script`). Returns what
/// gnuplot printed. Throws std::runtime_error when gnuplot is missing ("gnuplot not found:
/// install gnuplot-nox") or fails (its exit status and messages, and the script's path).
std::string run_gnuplot(const std::string& script, const std::string& commands = "");

/// Write DIR/<id>.gp, DIR/<id>.png and DIR/<id>.svg (DIR is created if needed), reading the
/// data from `csv_path`, which must hold csv_text(log) (its header is checked against
/// log.columns). Throws engine::DiagramError for an unknown column, std::runtime_error when the
/// log has no rows, the CSV does not match, a path holds a control character (nothing is
/// written then), or gnuplot fails.
/// The script refers to the CSV and the images by paths relative to DIR; the image carries
/// footer_text(run).
Rendered render(const Figure& fig, const engine::Log& log, const std::string& csv_path,
                const std::string& dir, const RunInfo& run = {});

/// The lines every script starts with after its header comment: script_dir from ARG0, here(p),
/// the defaults of csv, png_out and svg_out from `paths` (relative to the script's folder),
/// UTF-8 and comma-separated data.
std::string script_preamble(const ScriptPaths& paths);

/// The opening of the loop that draws a figure twice, PNG (pass 1) then SVG (pass 2), both at
/// `size` ("W,H" pixels) in the figure style's fonts; the caller closes the loop with "}".
std::string two_pass_terminals(const std::string& size);

/// The step every figure ends with: write DIR/<id>.gp with make_script(paths) (paths relative
/// to DIR: the CSV at csv_path, the images, `source` and the footer of `run`), then run gnuplot
/// on it to DIR/<id>.png and DIR/<id>.svg through temporary names, so a failure leaves no image
/// behind. Errors (a path gnuplot cannot take, gnuplot failing) are std::runtime_error
/// prefixed with `what`.
Rendered render_script(const std::string& what, const std::string& id,
                       const std::string& csv_path, const std::string& dir,
                       const std::string& source, const RunInfo& run,
                       const std::function<std::string(const ScriptPaths&)>& make_script);

/// The CSV columns a run of `cd` will write: "t", then every logged signal's columns, in order
/// (the same list Simulation puts in Log::columns). For checking figures before a run.
std::vector<std::string> logged_columns(const engine::CompiledDiagram& cd);

/// Parse every <figure> of `d` and check all of them against `columns`: one DiagramError listing
/// every problem. Call it before a run so that a misspelt figure does not wait for the results.
std::vector<Figure> check_figures(const engine::Diagram& d,
                                  const std::vector<std::string>& columns);

/// check_figures() against the log's columns (nothing is drawn if any figure is wrong), then
/// render each figure in file order.
std::vector<Rendered> render_all(const engine::Diagram& d, const engine::Log& log,
                                 const std::string& csv_path, const std::string& dir,
                                 const RunInfo& run = {});

}  // namespace plot
