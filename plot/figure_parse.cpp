// Parsing of <figure> elements (plot/figure.h): their attributes checked against what each
// element accepts, the figure's parameters substituted, each element turned into a Figure.
#include "plot/figure.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>

#include "engine/infra/text.h"
#include "plot/figure_names.h"

namespace plot {

namespace {

using engine::Diagnostic;
using engine::DiagramError;
using engine::ExtraElement;
using engine::SourceLoc;

const std::vector<std::string> kPanelAttrs = {"xlabel",  "ylabel", "x_range",
                                              "y_range", "aspect", "legend"};
const std::vector<std::string> kFigureOwnAttrs = {"id",   "number", "caption",
                                                  "note", "size",   "layout"};
const std::vector<std::string> kSeriesAttrs = {"x",     "y",     "style",      "every",
                                               "color", "width", "point_size", "title"};
const std::vector<std::string> kArrowsAttrs = {"x",     "y",     "dx",    "dy",    "scale",
                                               "every", "style", "color", "width", "title"};
const std::vector<std::string> kPolygonAttrs = {"x",     "y",     "every", "style",
                                                "color", "width", "title"};
const std::vector<std::string> kItemTags = {"series", "arrows", "polygon"};
const std::vector<std::string> kLegendWords = {"top",    "bottom",     "left",    "right", "center",
                                               "inside", "outside",    "above",   "below", "box",
                                               "opaque", "horizontal", "vertical"};

// gnuplot 5.4 `show colornames`.
// clang-format off
const std::vector<std::string> kColorNames = {
    "white", "black", "dark-grey", "red", "web-green", "web-blue", "dark-magenta", "dark-cyan",
    "dark-orange", "dark-yellow", "royalblue", "goldenrod", "dark-spring-green", "purple",
    "steelblue", "dark-red", "dark-chartreuse", "orchid", "aquamarine", "brown", "yellow",
    "turquoise", "grey0", "grey10", "grey20", "grey30", "grey40", "grey50", "grey60", "grey70",
    "grey", "grey80", "grey90", "grey100", "light-red", "light-green", "light-blue",
    "light-magenta", "light-cyan", "light-goldenrod", "light-pink", "light-turquoise", "gold",
    "green", "dark-green", "spring-green", "forest-green", "sea-green", "blue", "dark-blue",
    "midnight-blue", "navy", "medium-blue", "skyblue", "cyan", "magenta", "dark-turquoise",
    "dark-pink", "coral", "light-coral", "orange-red", "salmon", "dark-salmon", "khaki",
    "dark-khaki", "dark-goldenrod", "beige", "olive", "orange", "violet", "dark-violet", "plum",
    "dark-plum", "dark-olivegreen", "orangered4", "brown4", "sienna4", "orchid4",
    "mediumpurple3", "slateblue1", "yellow4", "sienna1", "tan1", "sandybrown", "light-salmon",
    "pink", "khaki1", "lemonchiffon", "bisque", "honeydew", "slategrey", "seagreen",
    "antiquewhite", "chartreuse", "greenyellow", "gray", "light-gray", "light-grey", "dark-gray",
    "slategray", "gray0", "gray10", "gray20", "gray30", "gray40", "gray50", "gray60", "gray70",
    "gray80", "gray90", "gray100"};
// clang-format on

// Message helpers shared with the engine's messages (user text clipped when echoed).
using engine::text::join;
using engine::text::quote;
using engine::text::trim;

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!cur.empty())
        out.push_back(std::move(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty())
    out.push_back(std::move(cur));
  return out;
}

[[noreturn]] void fail(const SourceLoc& loc, const std::string& message,
                       const std::string& hint = "") {
  Diagnostic d;
  d.loc = loc;
  d.message = message;
  d.hint = hint;
  throw DiagramError(d);
}

std::optional<double> to_double(const std::string& text) {
  const std::string t = trim(text);
  double v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    return std::nullopt;
  return v;
}

std::optional<int> to_int(const std::string& text) {
  const std::string t = trim(text);
  int v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
    return std::nullopt;
  return v;
}

// "AxB" with both integers; nullopt if malformed.
std::optional<std::pair<int, int>> to_pair(const std::string& text) {
  const std::string t = trim(text);
  const auto x = t.find_first_of("xX");
  if (x == std::string::npos)
    return std::nullopt;
  const auto a = to_int(t.substr(0, x));
  const auto b = to_int(t.substr(x + 1));
  if (!a || !b)
    return std::nullopt;
  return std::pair{*a, *b};
}

// The attributes of one element, checked against the names it accepts.
class Attrs {
 public:
  Attrs(const ExtraElement& e, std::string what, const std::vector<std::string>& known)
      : e_(e), what_(std::move(what)) {
    for (const auto& [name, value] : e.attributes) {
      if (std::find(known.begin(), known.end(), name) != known.end())
        continue;
      std::string msg =
          what_ + ": unknown attribute " + quote(name) + " (known: " + join(known) + ")";
      const auto close = engine::closest_names(name, known, 2, 1);
      if (!close.empty())
        msg += "; " + engine::did_you_mean(close);
      fail(e.loc, msg);
    }
  }

  std::optional<std::string> get(const std::string& key) const {
    if (!e_.has(key))
      return std::nullopt;
    return e_.get(key);
  }
  std::string require(const std::string& key) const {
    const auto v = get(key);
    if (!v)
      fail(e_.loc, what_ + " is missing required attribute " + quote(key));
    if (trim(*v).empty())
      fail(e_.loc, what_ + ": attribute " + quote(key) + " is empty");
    return *v;
  }
  [[noreturn]] void bad(const std::string& key, const std::string& expected,
                        const std::string& hint = "") const {
    fail(e_.loc, what_ + ": attribute " + key + "=\"" + e_.get(key) + "\": expected " + expected,
         hint);
  }

  int every() const {
    const auto v = get("every");
    if (!v)
      return 1;
    const auto n = to_int(*v);
    if (!n || *n < 1)
      bad("every", "an integer >= 1 (use the first row, then every N-th)");
    return *n;
  }
  std::optional<double> positive(const std::string& key) const {
    const auto v = get(key);
    if (!v)
      return std::nullopt;
    const auto d = to_double(*v);
    if (!d || !(*d > 0) || !std::isfinite(*d))
      bad(key, "a positive number");
    return d;
  }
  std::string color() const {
    const auto v = get("color");
    if (!v)
      return "";
    const std::string c = trim(*v);
    if (!c.empty() && c[0] == '#') {
      const bool hex =
          (c.size() == 7 || c.size() == 9) && std::all_of(c.begin() + 1, c.end(), [](char ch) {
            return std::isxdigit(static_cast<unsigned char>(ch));
          });
      if (!hex)
        bad("color", "\"#rrggbb\" (or \"#aarrggbb\") with hexadecimal digits");
      return c;
    }
    if (std::find(kColorNames.begin(), kColorNames.end(), c) == kColorNames.end()) {
      const auto close = engine::closest_names(c, kColorNames, 3, 3);
      bad("color",
          "a gnuplot colour name or \"#rrggbb\"" +
              (close.empty() ? "" : "; " + engine::did_you_mean(close)),
          "colour names: `gnuplot -e \"show colornames\"`");
    }
    return c;
  }
  Style style(Style fallback, const std::vector<Style>& allowed) const {
    const auto v = get("style");
    if (!v)
      return fallback;
    std::vector<std::string> names;
    for (Style s : allowed) {
      names.push_back(style_name(s));
      if (style_name(s) == trim(*v))
        return s;
    }
    const auto close = engine::closest_names(trim(*v), names, 2, 1);
    bad("style",
        "one of " + join(names) + (close.empty() ? "" : "; " + engine::did_you_mean(close)));
  }
  std::string expression(const std::string& key) const { return trim(require(key)); }

 private:
  const ExtraElement& e_;
  std::string what_;
};

Pen parse_pen(const Attrs& a, Style fallback, const std::vector<Style>& allowed) {
  Pen p;
  p.style = a.style(fallback, allowed);
  p.every = a.every();
  p.color = a.color();
  p.width = a.positive("width");
  p.title = a.get("title").value_or("");
  return p;
}

const std::vector<Style> kLineStyles = {Style::kLine, Style::kDashed, Style::kDotted};

void expect_leaf(const ExtraElement& e, const std::string& what) {
  if (!e.children.empty())
    fail(e.children.front().loc, what + ": unexpected element <" + e.children.front().tag + "> (" +
                                     what + " takes attributes only)");
}

Item parse_item(const ExtraElement& e, const std::string& where) {
  const std::string what = where + " <" + e.tag + ">";
  expect_leaf(e, what);
  if (e.tag == "series") {
    const Attrs a(e, what, kSeriesAttrs);
    Series s;
    s.x = a.expression("x");
    s.y = a.expression("y");
    s.pen = parse_pen(a, Style::kLine,
                      {Style::kLine, Style::kDashed, Style::kDotted, Style::kCross, Style::kCircle,
                       Style::kPoints});
    s.point_size = a.positive("point_size");
    s.loc = e.loc;
    return s;
  }
  if (e.tag == "arrows") {
    const Attrs a(e, what, kArrowsAttrs);
    Arrows r;
    r.x = a.expression("x");
    r.y = a.expression("y");
    r.dx = a.expression("dx");
    r.dy = a.expression("dy");
    if (a.get("scale")) {
      const auto s = to_double(*a.get("scale"));
      if (!s || !std::isfinite(*s) || *s == 0)
        a.bad("scale", "a non-zero number");
      r.scale = *s;
    }
    r.pen = parse_pen(a, Style::kLine, kLineStyles);
    r.loc = e.loc;
    return r;
  }
  // polygon (the caller checked the tag)
  const Attrs a(e, what, kPolygonAttrs);
  Polygon p;
  p.x = split_ws(a.require("x"));
  p.y = split_ws(a.require("y"));
  if (p.x.size() != p.y.size())
    fail(e.loc,
         what + ": x lists " + std::to_string(p.x.size()) + " vertices and y lists " +
             std::to_string(p.y.size()) + "; they must match",
         "vertices are whitespace-separated expressions, e.g. x=\"x1 x2 x3\" y=\"y1 y2 y3\"");
  if (p.x.size() < 2)
    fail(e.loc, what + ": a polygon needs at least 2 vertices, got " + std::to_string(p.x.size()),
         "vertices are whitespace-separated expressions, e.g. x=\"x1 x2 x3\" y=\"y1 y2 y3\"");
  p.pen = parse_pen(a, Style::kDashed, kLineStyles);
  p.loc = e.loc;
  return p;
}

Range parse_range(const Attrs& a, const std::string& key, const std::string& text) {
  const char* expected = "\"[a b]\" with numbers a < b (either may be * for automatic)";
  const std::string t = trim(text);
  if (t.size() < 2 || t.front() != '[' || t.back() != ']')
    a.bad(key, expected);
  const auto parts = split_ws(t.substr(1, t.size() - 2));
  if (parts.size() != 2)
    a.bad(key, expected);
  Range r;
  for (int i = 0; i < 2; ++i) {
    if (parts[i] == "*")
      continue;
    const auto v = to_double(parts[i]);
    if (!v || !std::isfinite(*v))
      a.bad(key, expected);
    (i == 0 ? r.lo : r.hi) = v;
  }
  if (r.lo && r.hi && !(*r.lo < *r.hi))
    a.bad(key, expected);
  return r;
}

// Panel settings from `own` (the <panel>, or the figure itself), falling back to `defaults`.
void parse_panel_settings(Panel& p, const Attrs& own, const Attrs* defaults) {
  auto value = [&](const std::string& key) -> std::pair<std::optional<std::string>, const Attrs*> {
    if (auto v = own.get(key))
      return {v, &own};
    if (defaults)
      if (auto v = defaults->get(key))
        return {v, defaults};
    return {std::nullopt, &own};
  };
  if (auto [v, a] = value("xlabel"); v)
    p.xlabel = *v;
  if (auto [v, a] = value("ylabel"); v)
    p.ylabel = *v;
  if (auto [v, a] = value("x_range"); v)
    p.x_range = parse_range(*a, "x_range", *v);
  if (auto [v, a] = value("y_range"); v)
    p.y_range = parse_range(*a, "y_range", *v);
  if (auto [v, a] = value("aspect"); v) {
    const std::string t = trim(*v);
    if (t != "equal" && t != "auto")
      a->bad("aspect", "\"equal\" or \"auto\"");
    p.aspect_equal = t == "equal";
  }
  if (auto [v, a] = value("legend"); v) {
    const auto words = split_ws(*v);
    if (words.size() == 1 && words[0] == "off") {
      p.legend = "off";
    } else {
      for (const auto& w : words) {
        if (std::find(kLegendWords.begin(), kLegendWords.end(), w) != kLegendWords.end())
          continue;
        const auto close = engine::closest_names(w, kLegendWords, 2, 1);
        a->bad("legend", "\"off\" or placement words (" + join(kLegendWords) + "), got " +
                             quote(w) + (close.empty() ? "" : "; " + engine::did_you_mean(close)));
      }
      if (words.empty())
        a->bad("legend", "\"off\" or placement words (" + join(kLegendWords) + ")");
      p.legend = join(words, " ");
    }
  }
}

bool valid_id(const std::string& id) {
  if (id.empty() || id[0] == '.' || id[0] == '-')
    return false;
  return std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

using detail::is_name_char;
using detail::is_name_start;

}  // namespace

Figure parse_figure(const ExtraElement& e) {
  ENGINE_DEMAND(e.tag == "figure");
  std::vector<std::string> known = kFigureOwnAttrs;
  known.insert(known.end(), kPanelAttrs.begin(), kPanelAttrs.end());
  Figure f;
  f.loc = e.loc;
  f.id = trim(e.get("id"));
  const std::string what = valid_id(f.id) ? "figure " + quote(f.id) : std::string("<figure>");
  const Attrs fa(e, what, known);
  fa.require("id");
  if (!valid_id(f.id))
    fa.bad("id", "a file stem of letters, digits, '_', '-' and '.' (not starting with '.' or '-')");
  f.number = trim(fa.get("number").value_or(""));
  f.caption = trim(fa.get("caption").value_or(""));
  f.note = trim(fa.get("note").value_or(""));
  if (auto v = fa.get("size")) {
    const auto wh = to_pair(*v);
    if (!wh || wh->first < 100 || wh->second < 100 || wh->first > 10000 || wh->second > 10000)
      fa.bad("size", "\"WxH\" in pixels, each 100..10000, e.g. \"900x650\"");
    f.width = wh->first;
    f.height = wh->second;
  }

  std::vector<const ExtraElement*> panels, items;
  for (const auto& c : e.children) {
    if (c.tag == "panel") {
      panels.push_back(&c);
    } else if (std::find(kItemTags.begin(), kItemTags.end(), c.tag) != kItemTags.end()) {
      items.push_back(&c);
    } else {
      std::vector<std::string> tags = {"panel"};
      tags.insert(tags.end(), kItemTags.begin(), kItemTags.end());
      const auto close = engine::closest_names(c.tag, tags, 2, 1);
      fail(c.loc, what + ": unknown element <" + c.tag + "> (known: " + join(tags) + ")" +
                      (close.empty() ? "" : "; " + engine::did_you_mean(close)));
    }
  }

  if (panels.empty()) {
    if (fa.get("layout"))
      fail(e.loc, what + ": layout=\"" + *fa.get("layout") + "\" needs <panel> children",
           "put each plot's <series>/<arrows>/<polygon> inside a <panel>, or drop layout");
    if (items.empty())
      fail(e.loc, what + " has nothing to plot",
           "add <series x=\"...\" y=\"...\"/> (or <arrows>, <polygon>, <panel>) children");
    Panel p;
    p.loc = e.loc;
    parse_panel_settings(p, fa, nullptr);
    for (const ExtraElement* c : items) p.items.push_back(parse_item(*c, what));
    f.panels.push_back(std::move(p));
    return f;
  }

  if (!items.empty())
    fail(items.front()->loc, what + ": <" + items.front()->tag + "> next to <panel> elements",
         "in a figure with panels every plot element goes inside a <panel>");
  f.rows = static_cast<int>(panels.size());
  f.cols = 1;
  if (auto v = fa.get("layout")) {
    const auto rc = to_pair(*v);
    if (!rc || rc->first < 1 || rc->second < 1 || rc->first > 20 || rc->second > 20)
      fa.bad("layout", "\"RxC\" rows x columns of panels, each 1..20, e.g. \"3x1\"");
    f.rows = rc->first;
    f.cols = rc->second;
    if (static_cast<int>(panels.size()) > f.rows * f.cols)
      fa.bad("layout", "room for all " + std::to_string(panels.size()) + " panels (" +
                           std::to_string(f.rows) + "x" + std::to_string(f.cols) + " has " +
                           std::to_string(f.rows * f.cols) + " cells)");
  }
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const ExtraElement& pe = *panels[i];
    const std::string pwhat = what + " panel " + std::to_string(i + 1);
    const Attrs pa(pe, pwhat, kPanelAttrs);
    Panel p;
    p.loc = pe.loc;
    parse_panel_settings(p, pa, &fa);
    for (const auto& c : pe.children) {
      if (std::find(kItemTags.begin(), kItemTags.end(), c.tag) == kItemTags.end()) {
        const auto close = engine::closest_names(c.tag, kItemTags, 2, 1);
        fail(c.loc, pwhat + ": unknown element <" + c.tag + "> (known: " + join(kItemTags) + ")" +
                        (close.empty() ? "" : "; " + engine::did_you_mean(close)));
      }
      p.items.push_back(parse_item(c, pwhat));
    }
    if (p.items.empty())
      fail(pe.loc, pwhat + " has nothing to plot", "add <series x=\"...\" y=\"...\"/> children");
    f.panels.push_back(std::move(p));
  }
  return f;
}

namespace {

// ${...} substitution in figure text (substitute_params in plot/figure.h), one text at a time.
class Substituter {
 public:
  Substituter(const std::vector<engine::ParamRecord>& params, const SourceLoc& loc,
              const std::string& what, const engine::ParameterTable* table)
      : params_(params), loc_(loc), what_(what), table_(table) {}

  // `depth`: how many ${name?...} alternatives the text stands in.
  std::string run(const std::string& text, int depth = 0) const {
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
      const bool dollar = text[i] == '$' && i + 1 < text.size() && text[i + 1] == '{';
      if (dollar) {
        const std::size_t open = i + 1;
        const std::size_t close = matching_brace(text, open);
        if (close == std::string::npos)
          unknown(text.substr(open + 1));
        out += dollar_form(text.substr(open + 1, close - open - 1), depth);
        i = close + 1;
        continue;
      }
      if (text[i] == '{') {  // {name}: the value when it names a parameter, else literal
        const std::size_t close = text.find('}', i);
        const std::string name =
            close == std::string::npos ? "" : trim(text.substr(i + 1, close - i - 1));
        if (const std::string* v = is_path(name) ? find(name) : nullptr) {
          out += *v;
          i = close + 1;
          continue;
        }
      }
      out += text[i++];
    }
    return out;
  }

 private:
  // The '}' that closes the '{' at `open` (braces nest), or npos.
  static std::size_t matching_brace(const std::string& text, std::size_t open) {
    int depth = 0;
    for (std::size_t k = open; k < text.size(); ++k) {
      if (text[k] == '{')
        ++depth;
      else if (text[k] == '}' && --depth == 0)
        return k;
    }
    return std::string::npos;
  }

  static bool is_path(const std::string& name) {
    if (name.empty() || name.back() == '.')
      return false;
    for (std::size_t k = 0; k < name.size(); ++k) {
      const bool start = k == 0 || name[k - 1] == '.';
      if (start ? !is_name_start(name[k]) : !(is_name_char(name[k]) || name[k] == '.'))
        return false;
    }
    return true;
  }

  // The value of `name`: a top-level parameter, or (with a table) a dotted path such as
  // loop.c, the value the subsystem instance used (its <subsystem> attribute or a --set).
  const std::string* find(const std::string& name) const {
    for (const auto& p : params_)
      if (p.name == name)
        return &p.value;
    if (table_ && name.find('.') != std::string::npos)
      if (const engine::ParameterEntry* e = table_->find(name))
        return &e->value;
    return nullptr;
  }

  // The inside of ${...}: "name", or "name?key=text|key=text|*=text".
  std::string dollar_form(const std::string& inside, int depth) const {
    const std::size_t q = inside.find('?');
    const std::string name = trim(inside.substr(0, q));
    const std::string* v = is_path(name) ? find(name) : nullptr;
    if (!v)
      unknown(name, q != std::string::npos);
    if (q == std::string::npos)
      return *v;
    if (depth >= kMaxChoiceDepth)
      fail(loc_, what_ + ": ${" + name + "?...} nested deeper than " +
                     std::to_string(kMaxChoiceDepth) + " choices");
    return choose(name, *v, inside.substr(q + 1), depth + 1);
  }

  // The text of the alternative whose key is `value` ('*': any other value). Every
  // alternative is substituted, so a misspelt name fails in every run, not only in the one
  // that picks it.
  std::string choose(const std::string& name, const std::string& value,
                     const std::string& alternatives, int depth) const {
    const std::string form = "${" + name + "?...}";
    std::vector<std::string> keys;
    std::optional<std::string> picked, fallback;
    std::size_t b = 0;
    int braces = 0;
    for (std::size_t k = 0; k <= alternatives.size(); ++k) {
      const char c = k < alternatives.size() ? alternatives[k] : '|';
      if (c == '{')
        ++braces;
      if (c == '}')
        --braces;
      if (c != '|' || braces > 0)
        continue;
      const std::string alt = alternatives.substr(b, k - b);
      b = k + 1;
      const std::size_t eq = alt.find('=');
      const std::string key = trim(alt.substr(0, eq));
      if (eq == std::string::npos || key.empty())
        fail(loc_, what_ + ": " + form + ": alternative " + quote(alt) + " is not VALUE=TEXT",
             "write ${" + name + "?VALUE=TEXT|VALUE=TEXT|*=TEXT}: the TEXT of the VALUE " + name +
                 " has in the run (* for any other value)");
      if (std::find(keys.begin(), keys.end(), key) != keys.end())
        fail(loc_, what_ + ": " + form + ": value " + quote(key) + " is given twice");
      keys.push_back(key);
      std::string text = run(alt.substr(eq + 1), depth);
      if (key == "*")
        fallback = std::move(text);
      else if (key == value)
        picked = std::move(text);
    }
    if (picked)
      return *picked;
    if (fallback)
      return *fallback;
    fail(loc_,
         what_ + ": " + form + ": " + name + " is " + quote(value) +
             " in this run, and no alternative names it (alternatives: " + join(keys) + ")",
         "add " + value + "=TEXT, or *=TEXT for every other value");
  }

  [[noreturn]] void unknown(const std::string& name, bool choice = false) const {
    std::vector<std::string> names;
    for (const auto& q : params_) names.push_back(q.name);
    std::string msg = what_ + ": \"${" + name + (choice ? "?...}" : "}") +
                      "\" is not a parameter of the diagram" +
                      (names.empty() ? " (it has none)" : " (parameters: " + join(names) + ")");
    auto near = engine::closest_names(name, names, 2, 1);
    if (table_ && near.empty())
      near = table_->suggestions(name);
    if (!near.empty())
      msg += "; " + engine::did_you_mean(near);
    fail(loc_, msg, "write {name} for text that is substituted only when it names a parameter");
  }

  static constexpr int kMaxChoiceDepth = 16;  // the recursion stays shallow on any text

  const std::vector<engine::ParamRecord>& params_;
  const SourceLoc& loc_;
  const std::string& what_;
  const engine::ParameterTable* table_;
};

}  // namespace

std::string substitute_params(const std::string& text,
                              const std::vector<engine::ParamRecord>& params,
                              const engine::SourceLoc& loc, const std::string& what,
                              const engine::ParameterTable* table) {
  return Substituter(params, loc, what, table).run(text);
}

namespace {

// A copy of a <figure> element with parameters substituted in its text attributes.
ExtraElement with_params(const ExtraElement& e, const std::vector<engine::ParamRecord>& params,
                         const engine::ParameterTable* table) {
  static const std::set<std::string> kText = {"caption", "note", "title", "xlabel", "ylabel"};
  ExtraElement c = e;
  for (auto& [name, value] : c.attributes)
    if (kText.count(name))
      value = substitute_params(value, params, e.loc, "<" + e.tag + "> attribute " + quote(name),
                                table);
  for (auto& child : c.children) child = with_params(child, params, table);
  return c;
}

}  // namespace

std::vector<Figure> parse_figures(const engine::Diagram& d) {
  std::vector<Figure> out;
  for (const auto& e : d.extras) {
    if (e.tag != "figure")
      continue;
    Figure f = parse_figure(with_params(e, d.params, d.parameters.get()));
    for (const auto& g : out)
      if (g.id == f.id)
        fail(f.loc,
             "figure " + quote(f.id) + ": duplicate id (first declared at " + g.loc.str() + ")",
             "each figure's id names its output files and must be unique");
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace plot
