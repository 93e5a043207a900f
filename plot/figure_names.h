#pragma once
// Names in figure text (plot/figure_parse.cpp's ${path} substitution, plot/figure_expr.cpp's
// expressions): a letter or '_', then letters, digits and '_'.

#include <cctype>

namespace plot::detail {

inline bool is_name_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
inline bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

}  // namespace plot::detail
