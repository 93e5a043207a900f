#include "report/html.h"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace report {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string url(const std::string& rel) {
  std::string o;
  for (unsigned char c : rel) {
    if (std::isalnum(c) || std::string("/._-=+~").find(static_cast<char>(c)) != std::string::npos) {
      o += static_cast<char>(c);
    } else {
      char b[4];
      std::snprintf(b, sizeof b, "%%%02X", c);
      o += b;
    }
  }
  return o;
}

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  char b[40];
  std::snprintf(b, sizeof b, "%.7g", v);
  return b;
}

const char* const kStyle = R"(
body { font-family: sans-serif; margin: 0 auto; max-width: 1250px; padding: 0 1.2em 3em;
       color: #222; line-height: 1.4; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #ccc; margin-top: 2.2em; }
section.figure { border-top: 1px solid #ddd; margin-top: 2em; padding-top: 0.5em; }
.meta { color: #666; font-size: 0.9em; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td.num { text-align: right; font-family: monospace; white-space: nowrap; }
tr.pass td.result { background: #d9f2d9; color: #135e13; font-weight: bold; }
tr.fail td.result { background: #f8d0d0; color: #8b0000; font-weight: bold; }
.badge { display: inline-block; padding: 0 0.45em; border-radius: 0.3em; font-size: 0.8em;
         font-weight: bold; vertical-align: middle; }
.badge.pass { background: #d9f2d9; color: #135e13; } .badge.fail { background: #f8d0d0; color: #8b0000; }
.badge.none { background: #eee; color: #555; }
#summary { font-size: 1.1em; } #summary td { padding: 0.3em 0.8em; }
#summary.failed { outline: 3px solid #c00; }
.pictures { display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
.pictures figure { margin: 0; max-width: 100%; }
.pictures img.plot { max-width: 100%; width: 760px; height: auto; border: 1px solid #ddd; }
.pictures iframe.viewer { width: 760px; max-width: 100%; height: 472px; border: 1px solid #ddd;
                          display: block; background: #fff; }
.warning { color: #8a5a00; font-weight: bold; }
img.diagram { max-width: 100%; max-height: 520px; border: 1px solid #ddd; background: #fff; }
blockquote { margin: 0.5em 0; padding: 0.3em 0.9em; border-left: 4px solid #9ab; background: #f6f8fa; }
.why { color: #555; font-size: 0.85em; }
table.facts { width: 100%; }
td.tol { min-width: 12em; max-width: 26em; }
.tolv { font-family: monospace; white-space: nowrap; }
td.metric { max-width: 24em; }
td.metric code { overflow-wrap: anywhere; }
td.result { text-align: center; }
.missing { color: #8b0000; font-weight: bold; }
ul.toc { columns: 3; font-size: 0.9em; }
code { font-size: 0.9em; }
)";

}  // namespace report
