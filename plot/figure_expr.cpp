// Figure expressions translated into gnuplot's (plot/figure.h: translate_expression), and a
// figure's expressions checked against the columns of a run (check_columns).
#include "plot/figure.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cctype>
#include <set>

#include "engine/infra/text.h"
#include "plot/figure_names.h"

namespace plot {

namespace {

using engine::Diagnostic;
using engine::DiagramError;
using engine::SourceLoc;

// gnuplot built-in functions and constants an expression may use besides columns.
const std::set<std::string> kFunctions = {
    "abs",   "acos",  "acosh", "asin",   "asinh",   "atan",   "atan2", "atanh", "besj0",
    "besj1", "besy0", "besy1", "ceil",   "cos",     "cosh",   "erf",   "erfc",  "exp",
    "floor", "gamma", "int",   "inverf", "invnorm", "lgamma", "log",   "log10", "norm",
    "sgn",   "sin",   "sinh",  "sqrt",   "tan",     "tanh",   "real",  "imag",  "arg"};
const std::set<std::string> kConstants = {"pi", "NaN"};

// Message helpers shared with the engine's messages (user text clipped when echoed).
using engine::text::join;
using engine::text::quote;
using engine::text::trim;

using detail::is_name_char;
using detail::is_name_start;

}  // namespace

std::string translate_expression(const std::string& expr, const std::vector<std::string>& columns) {
  const std::string& s = expr;
  if (trim(s).empty())
    throw std::invalid_argument("empty expression");
  std::string out;
  int depth = 0;
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      out += ' ';
      ++i;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               (c == '.' && i + 1 < n && std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
      const std::size_t b = i;
      while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
      if (i < n && s[i] == '.') {
        ++i;
        while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
      }
      if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        std::size_t j = i + 1;
        if (j < n && (s[j] == '+' || s[j] == '-'))
          ++j;
        if (j < n && std::isdigit(static_cast<unsigned char>(s[j]))) {
          i = j;
          while (i < n && std::isdigit(static_cast<unsigned char>(s[i]))) ++i;
        }
      }
      if (i < n && is_name_start(s[i]))
        throw std::invalid_argument("malformed number '" + s.substr(b, i + 1 - b) + "'");
      std::string num = s.substr(b, i - b);
      // gnuplot divides integers as integers (1/2 == 0): write integer literals as reals,
      // except exponents ((-2)**2.0 is complex in gnuplot).
      const std::string before = trim(out);
      const bool exponent = before.size() >= 2 && before.compare(before.size() - 2, 2, "**") == 0;
      if (!exponent && num.find_first_of(".eE") == std::string::npos)
        num += ".0";
      out += num;
    } else if (is_name_start(c)) {
      const std::size_t b = i;
      while (i < n && is_name_char(s[i])) ++i;
      while (i + 1 < n && s[i] == '.' && is_name_start(s[i + 1])) {
        ++i;
        while (i < n && is_name_char(s[i])) ++i;
      }
      while (i < n && s[i] == '[') {
        std::size_t j = i + 1;
        while (j < n && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
        if (j == i + 1 || j >= n || s[j] != ']')
          break;
        i = j + 1;
      }
      const std::string name = s.substr(b, i - b);
      const auto it = std::find(columns.begin(), columns.end(), name);
      if (it != columns.end()) {
        out += "column(" + std::to_string(it - columns.begin() + 1) + ")";
        continue;
      }
      std::size_t k = i;
      while (k < n && std::isspace(static_cast<unsigned char>(s[k]))) ++k;
      const bool call = k < n && s[k] == '(';
      if ((call && kFunctions.count(name)) || (!call && kConstants.count(name))) {
        out += name;
        continue;
      }
      std::string msg = "unknown column " + quote(name);
      if (kFunctions.count(name))
        msg += " (" + name + " is a function: write " + name + "(...))";
      // Short names are one edit from many others: allow fewer edits for them.
      const int max_edits = name.size() <= 3 ? 1 : 2;
      const auto close = engine::closest_names(name, columns, max_edits, 3);
      if (!close.empty())
        msg += "; " + engine::did_you_mean(close);
      throw ColumnError(name, msg);
    } else if (std::string("+-*/%()<>=!&|^~?:,").find(c) != std::string::npos) {
      if (c == '(')
        ++depth;
      if (c == ')' && --depth < 0)
        throw std::invalid_argument("unbalanced ')'");
      out += c;
      ++i;
    } else {
      throw std::invalid_argument(std::string("character '") + c +
                                  "' is not allowed in a figure expression");
    }
  }
  if (depth != 0)
    throw std::invalid_argument("unbalanced '(': " + std::to_string(depth) + " not closed");
  return out;
}

void check_columns(const Figure& fig, const std::vector<std::string>& columns) {
  std::vector<Diagnostic> problems;
  std::string known;
  const std::size_t kMaxListed = 40;
  for (std::size_t i = 0; i < columns.size() && i < kMaxListed; ++i)
    known += (i ? ", " : "") + columns[i];
  if (columns.size() > kMaxListed)
    known += ", ... (" + std::to_string(columns.size() - kMaxListed) + " more)";
  auto check = [&](const SourceLoc& loc, const std::string& where, const std::string& attr,
                   const std::string& expr) {
    try {
      translate_expression(expr, columns);
    } catch (const ColumnError& err) {
      Diagnostic d;
      d.loc = loc;
      d.message = where + " " + attr + "=\"" + expr + "\": " + err.what();
      d.hint =
          "columns of the run: " + known + " (add one with <log signal=\"...\" name=\"...\"/>)";
      problems.push_back(d);
    } catch (const std::invalid_argument& err) {
      Diagnostic d;
      d.loc = loc;
      d.message = where + " " + attr + "=\"" + expr + "\": " + err.what();
      problems.push_back(d);
    }
  };
  for (std::size_t p = 0; p < fig.panels.size(); ++p) {
    const std::string where =
        "figure " + quote(fig.id) +
        (fig.panels.size() > 1 ? " panel " + std::to_string(p + 1) : std::string());
    for (const Item& item : fig.panels[p].items) {
      if (const auto* s = std::get_if<Series>(&item)) {
        check(s->loc, where + " <series>", "x", s->x);
        check(s->loc, where + " <series>", "y", s->y);
      } else if (const auto* a = std::get_if<Arrows>(&item)) {
        check(a->loc, where + " <arrows>", "x", a->x);
        check(a->loc, where + " <arrows>", "y", a->y);
        check(a->loc, where + " <arrows>", "dx", a->dx);
        check(a->loc, where + " <arrows>", "dy", a->dy);
      } else if (const auto* g = std::get_if<Polygon>(&item)) {
        for (std::size_t v = 0; v < g->x.size(); ++v) {
          const std::string vertex = " (vertex " + std::to_string(v + 1) + ")";
          check(g->loc, where + " <polygon>", "x" + vertex, g->x[v]);
          check(g->loc, where + " <polygon>", "y" + vertex, g->y[v]);
        }
      }
    }
  }
  if (!problems.empty())
    throw DiagramError(problems);
}

}  // namespace plot
