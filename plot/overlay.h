#pragma once
/// Overlay plots: columns of several runs' CSV files in one picture (`blocksim plot`), in the
/// figures' style (plot/gnuplot.h: colour cycle, fonts, grid).

#include <optional>
#include <string>
#include <vector>

namespace plot {

struct Overlay {
  std::vector<std::string> csvs;    ///< run CSV files (header row of column names)
  std::vector<std::string> labels;  ///< one per CSV; default: the file stem
  std::string x = "t";              ///< x column
  std::vector<std::string> ys;      ///< y columns, each drawn for every CSV
  std::string title;                ///< "" = none
  std::optional<std::string> xlabel;  ///< default: the x column; "" = none
  std::optional<std::string> ylabel;  ///< default: the y column when there is one; "" = none
  int width = 900, height = 600;
};

/// The gnuplot script: one line per (CSV, y column), legend "<label>: <y>"; the same colour
/// per CSV, line styles solid/dashed/dotted per y column. Output path relative to nothing
/// (used as given). Every text goes into the script through engine/infra/quoting.h. Throws
/// std::runtime_error for a missing file or column (with the file's columns and a
/// did-you-mean; for a vector logged as NAME[1], NAME[2], ...: its element columns), or no y
/// column; engine::QuotingError for a file name with a control character.
std::string overlay_script(const Overlay& o, const std::string& out_png);

/// Write `out` (.png or .svg) atomically (OUT.part renamed on success).
void render_overlay(const Overlay& o, const std::string& out);

}  // namespace plot
