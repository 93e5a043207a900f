#pragma once
/// Figure declarations of an experiment: the `<figure>` elements of a diagram file, parsed and
/// checked against the columns of a run's CSV. Rendering is in plot/gnuplot.h.
///
/// An experiment file declares the dissertation figures it reproduces. The loader keeps each
/// `<figure>` verbatim (engine::ExtraElement); parse_figures() turns them into Figure values and
/// rejects anything it does not know (attribute or element), with file:line and the known names.
///
///   <figure id="fig_5_9" number="5.9" caption="Straight line with free resize: paths"
///           xlabel="x [m]" ylabel="y [m]" aspect="equal" size="900x700">
///     <series x="X" y="Y" width="3" title="centre"/>
///     <series x="x1_ref" y="y1_ref" style="cross" every="20" title="wheel 1 reference"/>
///     <arrows x="x1" y="y1" dx="cos(phi1)" dy="sin(phi1)" scale="0.04" every="50"/>
///     <polygon x="x1 x2 x3" y="y1 y2 y3" every="100" title="robot"/>
///   </figure>
///   <figure id="fig_7_8" number="7.8" caption="X, Y, θ vs time" layout="3x1" xlabel="t [s]">
///     <panel ylabel="X [m]">
///       <series x="t" y="X" title="measured"/>
///       <series x="t" y="X_ref" style="cross" every="25" title="reference"/>
///     </panel>
///     <panel ylabel="Y [m]"> ... </panel>
///     <panel ylabel="θ [rad]"> ... </panel>
///   </figure>
///
/// <figure> attributes
///   id        required; output file stem (letters, digits, '_', '-', '.'; unique per diagram)
///   number    dissertation figure number; the title line reads "Fig. <number> — <caption>"
///   caption   title text (the title is just the caption without a number; none without both)
///   note      small second title line, e.g. "profile: SPEC proposal P-1" for a [P] figure
///   (caption, note and the xlabel, ylabel and title of every element take the diagram's
///   parameters with the values the run used: ${a}, ${loop.c}, and ${loop.path?line=Straight
///   line|helix=Helix|*=...} for text chosen by a parameter's value; see substitute_params)
///   size      "WxH" image size in pixels, 100..10000 each; default 900x650
///   layout    "RxC" grid of <panel> children (row by row); default "Nx1" for N panels.
///             Requires <panel> children; the title spans the whole grid.
///   and the panel attributes below, which for a figure with panels are defaults of every panel.
///
/// Panel attributes (on <panel>, or on <figure> when it has no panels)
///   xlabel, ylabel     axis labels, shown literally (UTF-8: θ, κ, φ; '_' is not a subscript)
///   x_range, y_range   "[a b]" axis limits; either end may be "*" (automatic); default automatic
///   aspect             "equal" (1 m in x is as long as 1 m in y; both axes get one tic step)
///                      or "auto" (default)
///   legend             "off", or placement words for gnuplot's key: top bottom left right center
///                      inside outside above below box opaque horizontal vertical. Default:
///                      "outside right top" with aspect="equal" (a path leaves room beside
///                      it), "above" otherwise; never drawn over the data unless asked. A panel
///                      without titled elements has no legend.
///
/// Plot elements (children of <panel>, or of <figure> without panels), drawn in order:
///   <series x y [style every color width point_size title]>
///       a curve or markers through (x, y) for every selected row.
///   <arrows x y dx dy [scale every style color width title]>
///       an arrow from (x, y) to (x + scale·dx, y + scale·dy) for every selected row.
///   <polygon x y [every style color width title]>
///       x and y are whitespace-separated lists of vertex expressions of equal length (>= 2);
///       for every selected row a polygon through the vertices, closed when there are >= 3
///       (the robot triangle through its three wheels).
///   x, y, dx, dy    expressions (see translate_expression) over CSV column names
///   style           series: line (default) dashed dotted cross circle points;
///                   arrows: line (default) dashed dotted; polygon: dashed (default) line dotted
///   every           N >= 1: use the first row, then every N-th (default 1: every row)
///   color           gnuplot colour name ("dark-blue", "web-green", ...) or "#rrggbb"; default:
///                   the next colour of the cycle
///   width           line width (default 1.5 series, 1 arrows and polygons)
///   point_size      marker size of cross/circle/points (default 1.2; points 0.5)
///   scale           arrow length factor (default 1)
///   title           legend entry; none when absent (a polygon family has one entry in all)

#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "engine/model/diagram.h"
#include "engine/infra/errors.h"
#include "engine/loading/parameters.h"

namespace plot {

enum class Style { kLine, kDashed, kDotted, kCross, kCircle, kPoints };

/// Style name as written in XML ("line", "cross", ...).
std::string style_name(Style s);

/// Common drawing attributes of a plot element.
struct Pen {
  Style style = Style::kLine;
  int every = 1;                ///< first row, then every N-th
  std::string color;            ///< "" = next colour of the cycle
  std::optional<double> width;  ///< line width; absent = element default
  std::string title;            ///< legend entry, "" = none
};

struct Series {
  std::string x, y;  ///< expressions over column names
  Pen pen;
  std::optional<double> point_size;
  engine::SourceLoc loc;
};

struct Arrows {
  std::string x, y, dx, dy;  ///< expressions over column names
  double scale = 1.0;
  Pen pen;
  engine::SourceLoc loc;
};

struct Polygon {
  std::vector<std::string> x, y;  ///< one expression per vertex
  Pen pen{Style::kDashed, 1, "", std::nullopt, ""};
  engine::SourceLoc loc;
};

using Item = std::variant<Series, Arrows, Polygon>;

/// Axis limits; an absent end is automatic ("*").
struct Range {
  std::optional<double> lo, hi;
};

struct Panel {
  std::string xlabel, ylabel;
  Range x_range, y_range;
  bool aspect_equal = false;
  std::string legend;  ///< "off" or key placement words; "" = default placement
  std::vector<Item> items;
  engine::SourceLoc loc;
};

struct Figure {
  std::string id;
  std::string number;
  std::string caption;
  std::string note;
  int width = 900, height = 650;  ///< pixels
  int rows = 1, cols = 1;         ///< panel grid
  std::vector<Panel> panels;      ///< one for a figure without <panel> children
  engine::SourceLoc loc;

  /// "Fig. 5.9 — caption", "Fig. 5.9", "caption" or "".
  std::string title() const;
};

/// Parse one <figure> element. Throws engine::DiagramError (file:line, what is wrong, the known
/// names) for an unknown attribute or child, a missing or malformed value, or a layout too
/// small for its panels.
Figure parse_figure(const engine::ExtraElement& e);

/// Every <figure> of the diagram's extras, in file order; duplicate ids are an error. The text
/// attributes (caption, note, title, xlabel, ylabel) first get the diagram's parameters
/// substituted (substitute_params: top-level names and dotted paths such as ${loop.c}), with
/// the values the run used (--set included).
std::vector<Figure> parse_figures(const engine::Diagram& d);

/// Parameter substitution in figure text, with the values actually used (after --set):
///   ${name}   the value of parameter `name`; an unknown name is an error (file:line, the
///             parameters, a did-you-mean)
///   {name}    the same when `name` is a parameter; otherwise kept literally (so "{C}" in a
///             label stays "{C}")
///   ${sub.p}  with `table` (the diagram's ParameterTable): the value a dotted path had in the
///             run, e.g. ${loop.c}, the parameter c of subsystem instance loop as its
///             <subsystem> element or a --set gave it; {sub.p} likewise, literal if unknown
///   ${name?VALUE=TEXT|VALUE=TEXT|*=TEXT}
///             the TEXT of the alternative whose VALUE is the value `name` (or a dotted path)
///             had in the run; `*` matches any other value. VALUE is trimmed, TEXT is taken as
///             written up to the next top-level '|' (spaces and '=' kept) and is figure text
///             itself (${...} and {...} in it are substituted). A caption that names the
///             path a run used:
///               caption="${loop.path?line=Straight line|helix=Helix|user=User path}: size"
///             Errors (at `loc`): a value no alternative names and no `*`; an alternative that
///             is not VALUE=TEXT; a VALUE given twice; an unknown name in any alternative,
///             also one the run does not pick (every alternative is substituted); choices
///             nested more than 16 deep.
/// Numbers print as the loader formats them (ParamRecord::value: "0.464", "1"); a VALUE is
/// compared with that text (${c?1=...}).
std::string substitute_params(const std::string& text,
                              const std::vector<engine::ParamRecord>& params,
                              const engine::SourceLoc& loc, const std::string& what,
                              const engine::ParameterTable* table = nullptr);

/// A name in an expression that is not a column (nor a known function or constant).
class ColumnError : public std::invalid_argument {
 public:
  ColumnError(std::string name, const std::string& message)
      : std::invalid_argument(message), name_(std::move(name)) {}
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

/// Translate an expression over CSV column names to a gnuplot expression, each column name
/// becoming column(N) (1-based: the first column "t" is column(1)).
///
/// Names are identifiers with optional dotted parts and [k] suffixes ("X", "x1_ref", "r[1]",
/// "J[1][2]", "k1.rate.out"); a name is a column iff the CSV has a column of that name, which
/// takes precedence over everything else. Besides columns an expression may use numbers,
/// + - * / ** % ( ) , ?: comparisons, the constants pi and NaN and gnuplot's functions (abs
/// acos acosh asin asinh atan atan2 atanh ceil cos cosh erf erfc exp floor gamma int log log10
/// sgn sin sinh sqrt tan tanh ...). Quotes, ';', '$', '@', '#' and '`' are rejected (they would
/// change the gnuplot command). Throws ColumnError for an unknown name (with a did-you-mean)
/// and std::invalid_argument for other malformed text.
std::string translate_expression(const std::string& expr, const std::vector<std::string>& columns);

/// Check every expression of `fig` against `columns`; throws one engine::DiagramError listing
/// every problem (element file:line, attribute, the unknown name, a suggestion, known columns).
void check_columns(const Figure& fig, const std::vector<std::string>& columns);

}  // namespace plot
