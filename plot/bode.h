#pragma once
/// Bode figures (`blocksim bode`): magnitude [dB] over phase [deg] against a logarithmic
/// frequency axis, drawn with gnuplot in the style of the figures (plot/gnuplot.h: colour cycle,
/// fonts, grid), from the CSV the command wrote (`w` in its first column).
///
/// render_bode() writes into DIR:
///   ID.gp    the gnuplot script, kept for editing: `gnuplot ID.gp` rewrites the images,
///            `gnuplot -e "csv='other.bode.csv'" ID.gp` draws another CSV of the same columns
///   ID.png   pngcairo, the figure's size in pixels
///   ID.svg   svg, same size and content
/// Images are rendered to part files and renamed only when gnuplot succeeded.

#include <optional>
#include <string>
#include <vector>

#include "plot/gnuplot.h"

namespace plot {

/// One transfer function: its magnitude and phase columns of the CSV (1-based; column 1 is w).
struct BodeCurve {
  std::string title;  ///< legend entry, e.g. "x.out <- f.out"
  int mag_column = 2, phase_column = 3;
};

struct BodeFigure {
  std::string id;       ///< output file stem
  std::string title;    ///< first title line ("" = none)
  std::string note;     ///< smaller second title line ("" = none), e.g. the margins
  std::vector<BodeCurve> curves;
  std::vector<std::string> columns;  ///< the CSV's header, for the script's comment
  /// A loop's plot: the 0 dB and -180 deg lines, and dashed vertical lines at these frequencies
  /// (rad/s): the gain crossover (magnitude panel) and the phase crossover (phase panel).
  bool loop = false;
  std::optional<double> gain_crossover, phase_crossover;
  /// Discrete models: a dotted vertical line at the Nyquist frequency pi/h (rad/s).
  std::optional<double> nyquist;
  int width = 900, height = 700;
};

/// The gnuplot script of `fig` reading `paths.csv` and writing `paths.png` and `paths.svg`
/// (relative paths are relative to the script's folder). Every text goes through
/// engine/infra/quoting.h; engine::QuotingError for a path with a control character.
std::string bode_script(const BodeFigure& fig, const ScriptPaths& paths);

/// Write DIR/<id>.gp, .png and .svg from the CSV `csv_path`. Throws std::runtime_error when
/// gnuplot is missing or fails (the old images, if any, are left), or a path holds a control
/// character.
Rendered render_bode(const BodeFigure& fig, const std::string& csv_path, const std::string& dir,
                     const RunInfo& run = {});

}  // namespace plot
