#include "engine/infra/text.h"

#include <charconv>
#include <cmath>

namespace engine::text {

namespace {

bool blank_char(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

}  // namespace

std::string clip(std::string_view s, std::size_t limit) {
  if (s.size() <= limit)
    return std::string(s);
  std::size_t cut = limit;
  // Back up over UTF-8 continuation bytes (10xxxxxx) so a character is never split.
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  std::size_t more = 0;  // characters (UTF-8 sequences) left out
  for (std::size_t i = cut; i < s.size(); ++i)
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80)
      ++more;
  return std::string(s.substr(0, cut)) + "\xE2\x80\xA6 (" + std::to_string(more) +
         " more characters)";
}

std::string clip_quoted(std::string_view message, std::size_t limit) {
  std::string out;
  std::size_t i = 0;
  while (i < message.size()) {
    const std::size_t open = message.find('\'', i);
    if (open == std::string_view::npos) {
      out.append(message.substr(i));
      break;
    }
    const std::size_t close = message.find('\'', open + 1);
    if (close == std::string_view::npos) {
      out.append(message.substr(i, open - i));
      out += "'" + clip(message.substr(open + 1));
      break;
    }
    out.append(message.substr(i, open - i));
    out += "'" + clip(message.substr(open + 1, close - open - 1), limit) + "'";
    i = close + 1;
  }
  return out;
}

std::string quote(std::string_view s) {
  return "'" + clip(s) + "'";
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i)
      s += sep;
    s += items[i];
  }
  return s;
}

std::string list(const std::vector<std::string>& items, std::size_t limit) {
  std::string s;
  for (std::size_t i = 0; i < items.size() && i < limit; ++i) {
    if (i)
      s += ", ";
    s += clip(items[i]);
  }
  if (items.size() > limit)
    s += ", \xE2\x80\xA6 (" + std::to_string(items.size() - limit) + " more)";
  return s;
}

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && blank_char(s[b])) ++b;
  while (e > b && blank_char(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

bool is_blank(std::string_view s) {
  for (char c : s)
    if (!blank_char(c))
      return false;
  return true;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z')
      c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::string format_number(double x) {
  if (x == 0.0)
    return "0";  // also -0.0
  if (std::isnan(x))
    return "nan";
  if (std::isinf(x))
    return x > 0 ? "inf" : "-inf";
  char buf[64];
  const double a = std::fabs(x);
  std::to_chars_result r;
  if (a >= 1e-5 && a < 1e16) {
    r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed);
  } else {
    r = std::to_chars(buf, buf + sizeof buf, x);
  }
  std::string s(buf, r.ptr);
  const auto epos = s.find('e');
  if (epos != std::string::npos) {
    std::string mant = s.substr(0, epos), exp = s.substr(epos + 1);
    std::string sign;
    if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) {
      if (exp[0] == '-')
        sign = "-";
      exp.erase(0, 1);
    }
    while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
    s = mant + "e" + sign + exp;
  }
  return s;
}

}  // namespace engine::text
