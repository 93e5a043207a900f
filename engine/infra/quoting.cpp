#include "engine/infra/quoting.h"

#include "engine/infra/text.h"

namespace engine {

namespace {

bool is_control(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

std::string escape_of(char c) {
  switch (c) {
    case '\n':
      return "\\n";
    case '\t':
      return "\\t";
    case '\r':
      return "\\r";
    default: {
      static const char* hex = "0123456789abcdef";
      const auto u = static_cast<unsigned char>(c);
      return std::string("\\x") + hex[u >> 4] + hex[u & 15];
    }
  }
}

std::string name_of(char c) {
  switch (c) {
    case '\n':
      return "a line feed (\\n)";
    case '\t':
      return "a tab (\\t)";
    case '\r':
      return "a carriage return (\\r)";
    default:
      return "a control character (" + escape_of(c) + ")";
  }
}

// gnuplot string of text that holds no control character: single-quoted. gnuplot's scanner
// takes a doubled quote inside '...' only after another character (a string starting with
// a quote, or two quotes in a row, are errors), so each quote is the separate string "'"
// joined on with '.': it's -> 'it'."'".'s'.
std::string single_quoted(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'.\"'\".'";
    else
      out += c;
  }
  return out + "'";
}

std::string dot_body(std::string_view text, std::string_view also_escaped) {
  std::string o;
  o.reserve(text.size());
  for (const char c : text) {
    if (c == '"' || c == '\\' || also_escaped.find(c) != std::string_view::npos) {
      o += '\\';
      o += c;
    } else if (c == '\n') {
      o += "\\n";
    } else if (c == '\r') {
      continue;
    } else if (is_control(c)) {
      o += ' ';
    } else {
      o += c;
    }
  }
  return o;
}

}  // namespace

std::size_t find_control(std::string_view s) {
  for (std::size_t i = 0; i < s.size(); ++i)
    if (is_control(s[i]))
      return i;
  return std::string_view::npos;
}

std::string visible_controls(std::string_view s) {
  std::string out;
  for (char c : s) out += is_control(c) ? escape_of(c) : std::string(1, c);
  return out;
}

std::string controls_to_spaces(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (is_control(c))
      c = ' ';
  return out;
}

std::string gnuplot_text(std::string_view text) {
  return single_quoted(controls_to_spaces(text));
}

std::string gnuplot_path(std::string_view path, std::string_view what) {
  const std::size_t bad = find_control(path);
  if (bad != std::string_view::npos)
    throw QuotingError(std::string(what) + " " + text::quote(visible_controls(path)) +
                                " holds " + name_of(path[bad]) + " at byte " +
                                std::to_string(bad + 1) +
                                ": gnuplot cannot take a file name with control characters");
  return single_quoted(path);
}

std::string gnuplot_enhanced_body(std::string_view text) {
  std::string out;
  for (char c : controls_to_spaces(text)) {
    if (std::string_view("\\^_@&~{}").find(c) != std::string_view::npos)
      out += '\\';
    out += c;
  }
  return out;
}

std::string gnuplot_lines(std::string_view text) {
  std::string out;
  std::size_t b = 0;
  while (true) {
    const std::size_t e = text.find('\n', b);
    out += gnuplot_text(text.substr(b, e == std::string_view::npos ? e : e - b));
    if (e == std::string_view::npos)
      return out;
    out += ".\"\\n\".";
    b = e + 1;
  }
}

std::string gnuplot_comment(std::string_view text) {
  std::string out = controls_to_spaces(text);
  if (!out.empty() && out.back() == '\\')
    out += ' ';
  return out;
}

std::string dot_escape(std::string_view text) {
  return dot_body(text, "");
}

std::string dot_quoted(std::string_view text) {
  return "\"" + dot_body(text, "") + "\"";
}

std::string dot_record_field(std::string_view text) {
  return dot_body(text, "{}|<>");
}

}  // namespace engine
