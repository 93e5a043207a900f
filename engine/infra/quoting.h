#pragma once
/// Quoting of user text written into the scripts blocksim hands to other programs: gnuplot
/// scripts (`plot`, figures) and Graphviz DOT files (`draw`, `graph`). Every string from a user
/// (file names, labels, titles, ids, column names) goes into such a file through one of these
/// functions, never pasted between quotes by hand.
///
/// gnuplot: user text is always written as single-quoted strings. gnuplot expands nothing
/// inside single quotes: no backquote command substitution (which it does inside double
/// quotes: "`cmd`" runs cmd), no @macro, no backslash escapes. A quote in the text is the
/// constant "'" joined on with gnuplot's '.' operator (it's -> 'it'."'".'s'): gnuplot's
/// scanner reads a doubled quote only after another character. Every text is thus a string
/// expression, which gnuplot takes wherever a string goes (set title, plot FILE, title,
/// set output, set label, assignments). A control character would end the command (a newline
/// starts a new command, which could be `system(...)`), so:
///   - display text (labels, titles, legend entries, comments): every control character
///     (U+0000..U+001F, U+007F) becomes a space;
///   - a path gnuplot must open or write: a control character is refused (QuotingError naming
///     the path, with the character shown as an escape): the file could not be found
///     under any other name.
///
/// DOT: text goes into double-quoted strings with '"' and '\' escaped; a line feed becomes
/// DOT's line break "\n", a carriage return is dropped, other control characters become spaces
/// (DOT has no escape for them). A quoted DOT string is never HTML-like, so '<' needs nothing.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace engine {

/// Text that cannot be written into a script as it is (a control character in a path).
class QuotingError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Position of the first control character (U+0000..U+001F, U+007F) in `s`, or npos.
std::size_t find_control(std::string_view s);

/// `s` with every control character written as an escape ("\n", "\t", "\r", "\x1b"), for
/// echoing such text in a message.
std::string visible_controls(std::string_view s);

/// `s` with every control character replaced by a space.
std::string controls_to_spaces(std::string_view s);

/// gnuplot single-quoted string showing `text` as it is (control characters as spaces). Use
/// with `noenhanced` (or on a terminal without enhanced text).
std::string gnuplot_text(std::string_view text);

/// gnuplot single-quoted string of a path that gnuplot opens or writes. Throws QuotingError
/// when the path holds a control character: "<what> '<path>' holds a line
/// feed (\n) at byte N: gnuplot cannot take a file name with control characters".
std::string gnuplot_path(std::string_view path, std::string_view what);

/// `text` for gnuplot's enhanced-text mode, shown literally: the markup characters
/// ^ _ @ & ~ { } and '\' escaped with a backslash, control characters as spaces. Not quoted:
/// the caller may add markup around it and quotes it with gnuplot_lines().
std::string gnuplot_enhanced_body(std::string_view text);

/// gnuplot string expression of `text` that may hold line feeds: single-quoted pieces joined
/// by "\n" ('line 1'."\n".'line 2'); other control characters as spaces. The only
/// double-quoted string in it is the constant "\n".
std::string gnuplot_lines(std::string_view text);

/// `text` as the rest of a gnuplot comment line: control characters as spaces, and a space
/// after a final '\' (which would continue the comment onto the next line).
std::string gnuplot_comment(std::string_view text);

/// Body of a DOT double-quoted string (escString) showing `text`: '"' and '\' escaped, a line
/// feed as "\n", CR dropped, other control characters as spaces.
std::string dot_escape(std::string_view text);

/// dot_escape(text) between double quotes: a DOT ID or attribute value.
std::string dot_quoted(std::string_view text);

/// Text of one field of a record label (shape=record), for use inside a DOT double-quoted
/// string: dot_escape() plus the record syntax characters { } | < > escaped with a backslash.
std::string dot_record_field(std::string_view text);

}  // namespace engine
