#pragma once
/// Small text helpers shared by every message the engine and the CLI build: quoting, lists,
/// trimming, number and time formatting, and the cap on echoed user text.
///
/// Any user text echoed into a message goes through clip() (quote() does it): a 1 MB
/// expression or id is shown as its first kEchoLimit characters and "… (N more characters)",
/// so no message grows with the input.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace engine::text {

/// Characters of user text a message echoes before clip() cuts it.
inline constexpr std::size_t kEchoLimit = 200;
/// Items of a list a message shows before list() cuts it.
inline constexpr std::size_t kListLimit = 20;

/// `s` itself when it has at most `limit` bytes; else its first `limit` bytes (never cutting a
/// UTF-8 sequence) and "… (N more characters)" (N counts UTF-8 characters).
std::string clip(std::string_view s, std::size_t limit = kEchoLimit);

/// `message` with every '...'-quoted span longer than `limit` clipped: the backstop that keeps
/// any diagnostic short whatever user text was pasted into it (Diagnostic::str applies it).
std::string clip_quoted(std::string_view message, std::size_t limit = kEchoLimit);

/// "'s'", with `s` clipped.
std::string quote(std::string_view s);

/// Items joined by `sep`.
std::string join(const std::vector<std::string>& items, std::string_view sep = ", ");

/// Items joined by ", ", each clipped; after `limit` items "… (N more)".
std::string list(const std::vector<std::string>& items, std::size_t limit = kListLimit);

/// `s` without leading and trailing blanks (space, tab, CR, LF, FF, VT).
std::string trim(std::string_view s);

/// True when `s` is empty or only blanks.
bool is_blank(std::string_view s);

/// ASCII lower case.
std::string lower(std::string_view s);

/// Shortest text that reads back as the same double: fixed notation for moderate magnitudes,
/// else exponent notation without '+' and leading exponent zeros ("2", "0.1", "1e-8", "1e20",
/// "inf", "-inf", "nan"). Never "-0.000000".
std::string format_number(double x);

/// A time in seconds for messages: format_number(t) (the caller writes the unit).
inline std::string format_time(double t) {
  return format_number(t);
}

}  // namespace engine::text
