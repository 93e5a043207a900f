#pragma once
/// The look every blocksim figure shares (plot/gnuplot.cpp's figures, plot/bode.cpp's Bode
/// plots): one colour cycle and one font per terminal.

#include <string>
#include <vector>

namespace plot {

/// Colour cycle for elements without a colour (MATLAB's, which prints well in colour and grey).
inline const std::vector<std::string> kCycle = {"#0072bd", "#d95319", "#edb120", "#7e2f8e",
                                                "#77ac30", "#4dbeee", "#a2142f", "#404040"};
inline constexpr const char* kPngFont = "sans,11";        // fontconfig: DejaVu Sans or the like
inline constexpr const char* kSvgFont = "sans-serif,11";  // CSS generic family: browsers know it

}  // namespace plot
