// The Figure values' own functions (plot/figure.h); parsing is in plot/figure_parse.cpp, the
// expressions in plot/figure_expr.cpp.
#include "plot/figure.h"

namespace plot {

std::string style_name(Style s) {
  switch (s) {
    case Style::kLine:
      return "line";
    case Style::kDashed:
      return "dashed";
    case Style::kDotted:
      return "dotted";
    case Style::kCross:
      return "cross";
    case Style::kCircle:
      return "circle";
    case Style::kPoints:
      return "points";
  }
  return "?";
}

std::string Figure::title() const {
  if (!number.empty() && !caption.empty())
    return "Fig. " + number + " \u2014 " + caption;
  if (!number.empty())
    return "Fig. " + number;
  return caption;
}

}  // namespace plot
