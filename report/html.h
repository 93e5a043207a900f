#pragma once
// The HTML of the conformance report page: escaping, relative links, numbers, the style sheet.

#include <string>

namespace report {

/// `s` as HTML text or attribute value (& < > " escaped).
std::string esc(const std::string& s);

/// A relative path inside the report folder as a URL: each segment percent-encoded where needed
/// (run names may hold '=' or '+', which are fine; spaces and '#' are not).
std::string url(const std::string& rel);

/// A number as the page shows it (%.7g; "NaN").
std::string num(double v);

/// The page's inline style sheet.
extern const char* const kStyle;

}  // namespace report
