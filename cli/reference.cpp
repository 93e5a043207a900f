#include "cli/reference.h"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <utility>

#include "engine/output/run_record.h"

namespace cli {
namespace {

using Str = std::string;

// ---- what every form says besides the tables ------------------------------------------------
// Prose is Markdown with `code` spans only: the manual page sets those in bold.

const char* const kName = "simulate, analyse and draw block diagrams";

const char* const kIntro =
    "blocksim simulates, analyses and draws block diagrams written in XML. Every command takes "
    "its operands and options after its name: `blocksim COMMAND ARGUMENTS [options]`.";

const char* const kOptionRules =
    "Options may stand before or after the operands. An option's value follows it after a "
    "space (`--out DIR`, not `--out=DIR`). An option marked (repeatable) may be given more than "
    "once; one marked (required) must be given. This reference, `blocksim --help` and "
    "`blocksim COMMAND --help` are printed from the same table of commands and options.";

const char* const kInstalled =
    "An installed blocksim (the Debian package, or `cmake --install`) comes with its manual "
    "page (`man blocksim`) and its bash completion, which bash-completion loads the first time "
    "Tab is pressed after `blocksim`. Without them, `source <(blocksim help --format bash)` "
    "turns the completion on in the current shell (put it in ~/.bashrc for every shell) and "
    "`blocksim help --format man | man -l -` shows the manual page.";

const char* const kSeeAlso =
    "The user's guide: the docs folder of the blocksim sources, starting with docs/README.md.";

// The forms the parser knows besides the commands (parse() in cli/options.cpp).
std::vector<std::pair<Str, Str>> meta_forms() {
  Str formats;
  for (const auto& f : help_formats()) formats += (formats.empty() ? "" : "|") + f;
  return {
      {"blocksim --help", "every command and every option"},
      {"blocksim COMMAND --help", "the command's synopsis and options (also: blocksim help COMMAND)"},
      {"blocksim help --format " + formats,
       "this reference as Markdown, as a manual page (roff) or as a bash completion script"},
      {"blocksim --version", "the version"},
  };
}

// The exit statuses, one per code: "0 success", "1 diagram error (load, compile, settings)", ...
std::vector<std::pair<Str, Str>> exit_statuses() {
  std::vector<std::pair<Str, Str>> out;
  const Str text = exit_status_text();
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t end = i;  // the next ", " before a digit, or the end
    while ((end = text.find(", ", end)) != Str::npos &&
           !(end + 2 < text.size() && std::isdigit(static_cast<unsigned char>(text[end + 2]))))
      end += 2;
    const Str item = text.substr(i, end == Str::npos ? Str::npos : end - i);
    const auto sp = item.find(' ');
    out.emplace_back(item.substr(0, sp), sp == Str::npos ? "" : item.substr(sp + 1));
    i = end == Str::npos ? text.size() : end + 2;
  }
  return out;
}

std::vector<const OptionSpec*> options_of(const Str& command) {
  std::vector<const OptionSpec*> out;
  for (const auto& row : option_table())
    if (takes_option(row, command)) out.push_back(&row);
  return out;
}

// The sentence about a command's operands, without its final period.
Str operand_sentence(const CommandSpec& c) {
  switch (c.kind) {
    case Operands::kOne:
      return "Operand: " + c.operand_message;
    case Operands::kMany:
      return "Operands: " + c.operand_message;
    case Operands::kOptional: {
      Str name = c.operands;
      name.erase(std::remove(name.begin(), name.end(), '['), name.end());
      name.erase(std::remove(name.begin(), name.end(), ']'), name.end());
      return "Operand (optional): " + name;
    }
    case Operands::kNone:
      return "Takes no " + (c.operand_message.empty() ? Str("operand") : c.operand_message);
  }
  return "";
}

// "RUN.csv..." -> "RUN.csv", "[TYPE]" -> "TYPE".
Str bare_metavar(Str m) {
  m.erase(std::remove(m.begin(), m.end(), '['), m.end());
  m.erase(std::remove(m.begin(), m.end(), ']'), m.end());
  while (!m.empty() && m.back() == '.') m.pop_back();
  return m;
}

bool is_word(const Str& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
  });
}

ValueCompletion completion_of_metavar(const Str& metavar) {
  ValueCompletion c;
  const Str m = bare_metavar(metavar);
  if (m == "DIR") {
    c.kind = ValueCompletion::Kind::kDirectories;
  } else if (m == "FILE") {
    c.kind = ValueCompletion::Kind::kFiles;
  } else if (m == "TYPE") {
    c.kind = ValueCompletion::Kind::kBlockTypes;
  } else if (const auto dot = m.rfind('.'); dot != Str::npos && dot > 0 && dot + 1 < m.size()) {
    const Str ext = m.substr(dot + 1);
    if (std::all_of(ext.begin(), ext.end(),
                    [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)); })) {
      c.kind = ValueCompletion::Kind::kFiles;
      c.extension = ext;
    }
  }
  return c;
}

// ---- Markdown --------------------------------------------------------------------------------

// Text shown as it is: the characters Markdown would take as markup are escaped. `cell`: also
// the table's column separator.
Str md(const Str& text, bool cell = false) {
  Str out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    const auto word_char = [&](std::size_t j) {
      return j < text.size() && std::isalnum(static_cast<unsigned char>(text[j]));
    };
    const bool escape = ch == '\\' || ch == '`' || ch == '*' || ch == '<' || ch == '>' ||
                        (ch == '|' && cell) ||
                        (ch == '_' && !(i > 0 && word_char(i - 1) && word_char(i + 1)));
    if (escape) out += '\\';
    out += ch;
  }
  return out;
}

}  // namespace

std::string markdown_reference() {
  Str s =
      "<!-- Generated from the command line's option table (cli/options.cpp) by `blocksim help "
      "--format markdown`; BLOCKSIM_UPDATE_DOCS=1 build/tests/cli_tests -tc=\"docs/cli.md*\" "
      "rewrites it. -->\n"
      "# The command line\n\n";
  s += Str(kIntro) + "\n\n" + kOptionRules + "\n\n";
  s += "## Help, manual page and completion\n\n| command | prints |\n|---|---|\n";
  for (const auto& [form, what] : meta_forms()) {
    Str code;  // a | in a code span of a table cell is escaped too
    for (const char ch : form) code += ch == '|' ? Str("\\|") : Str(1, ch);
    s += "| `" + code + "` | " + md(what, true) + " |\n";
  }
  s += "\n" + Str(kInstalled) + "\n\n";
  s += "## Commands\n\n| command | what it does |\n|---|---|\n";
  for (const auto& c : command_table())
    s += "| [`" + c.name + (c.operands.empty() ? "" : " " + c.operands) + "`](#" + c.name +
         ") | " + md(c.summary, true) + " |\n";
  for (const auto& c : command_table()) {
    s += "\n## " + c.name + "\n\n```text\n" + command_synopsis(c) + "\n```\n\n";
    s += md(c.summary) + "\n\n" + md(operand_sentence(c)) + ".\n\nOptions:\n\n";
    for (const OptionSpec* row : options_of(c.name))
      s += "- `" + option_usage(*row) + "`: " + md(option_description(*row)) + "\n";
  }
  s += "\n## Exit status\n\n| status | meaning |\n|---|---|\n";
  for (const auto& [code, meaning] : exit_statuses())
    s += "| " + code + " | " + md(meaning, true) + " |\n";
  return s;
}

// ---- manual page -------------------------------------------------------------------------------

namespace {

// Text on a line of its own: backslashes and minus signs escaped, a leading '.' or '\'' kept
// from being read as a request.
Str roff(const Str& text) {
  Str out;
  for (const char ch : text) {
    if (ch == '\\')
      out += "\\e";
    else if (ch == '-')
      out += "\\-";
    else
      out += ch;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

// Prose: its `code` spans in bold.
Str roff_prose(const Str& text) {
  Str out;
  bool code = false;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto tick = text.find('`', i);
    const Str part = text.substr(i, tick == Str::npos ? Str::npos : tick - i);
    out += roff(part);
    if (tick == Str::npos) break;
    out += code ? "\\fR" : "\\fB";
    code = !code;
    i = tick + 1;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

Str roff_option(const OptionSpec& row) {
  Str s = row.alias.empty() ? "" : "\\fB" + roff(row.alias) + "\\fR, ";
  s += "\\fB" + roff(row.name) + "\\fR";
  if (!row.metavar.empty()) s += " \\fI" + roff(row.metavar) + "\\fR";
  return s;
}

// A term on a line of its own, its description indented below (.TP would put the description
// beside a term narrower than the indent).
Str item(const Str& term, const Str& description) {
  return ".PP\n" + term + "\n.RS\n" + description + "\n.RE\n";
}

}  // namespace

std::string man_page() {
  Str s = ".\\\" The manual page of blocksim, printed by `blocksim help --format man` from the\n"
          ".\\\" command line's option table.\n";
  s += ".TH BLOCKSIM 1 \"\" \"blocksim " + Str(engine::blocksim_version()) +
       "\" \"User Commands\"\n";
  s += ".nh\n.ad l\n.SH NAME\nblocksim \\- " + roff(kName) + "\n";
  s += ".SH SYNOPSIS\n.nf\n\\fBblocksim\\fR \\fICOMMAND\\fR \\fIARGUMENTS\\fR [\\fIoptions\\fR]\n";
  for (const auto& [form, what] : meta_forms()) s += roff(form) + "\n";
  s += ".fi\n.SH DESCRIPTION\n" + roff_prose(kIntro) + "\n.PP\n" + roff_prose(kOptionRules) +
       "\n.SH HELP\n";
  for (const auto& [form, what] : meta_forms())
    s += item("\\fB" + roff(form) + "\\fR", roff(what));
  s += ".PP\n" + roff_prose(kInstalled) + "\n.SH COMMANDS\n";
  for (const auto& c : command_table()) {
    const Str syn = command_synopsis(c);
    const Str head = "blocksim " + c.name;
    s += ".SS " + roff(c.name) + "\n\\fB" + roff(head) + "\\fR" + roff(syn.substr(head.size())) +
         "\n.PP\n" + roff(c.summary) + "\n.PP\n" + roff(operand_sentence(c)) + ".\n";
    for (const OptionSpec* row : options_of(c.name))
      s += item(roff_option(*row), roff(option_description(*row)));
  }
  s += ".SH \"EXIT STATUS\"\n";
  for (const auto& [code, meaning] : exit_statuses())
    s += ".TP\n" + roff(code) + "\n" + roff(meaning) + "\n";
  s += ".SH \"SEE ALSO\"\n" + roff(kSeeAlso) + "\n";
  return s;
}

// ---- bash completion ---------------------------------------------------------------------------

namespace {

Str join(const std::vector<Str>& words, const char* sep = " ") {
  Str s;
  for (const auto& w : words) s += (s.empty() ? "" : sep) + w;
  return s;
}

// The shell words that fill COMPREPLY for `c` (a function of the script's preamble).
Str bash_action(const ValueCompletion& c) {
  switch (c.kind) {
    case ValueCompletion::Kind::kWords:
      return "_blocksim_words '" + join(c.words) + "'";
    case ValueCompletion::Kind::kDirectories:
      return "_blocksim_dirs";
    case ValueCompletion::Kind::kFiles:
      return c.extension.empty() ? "_blocksim_files" : "_blocksim_files " + c.extension;
    case ValueCompletion::Kind::kBlockTypes:
      return "_blocksim_types";
    case ValueCompletion::Kind::kNothing:
      break;
  }
  return ":";
}

const char* const kBashPreamble = R"(# bash completion for blocksim, printed by `blocksim help --format bash` from the
# command line's option table. In a shell: source <(blocksim help --format bash)

# COMPREPLY: the words of $1 that start with the word being completed ($cur).
_blocksim_words() {
  mapfile -t COMPREPLY < <(compgen -W "$1" -- "$cur")
}

_blocksim_dirs() {
  compopt -o filenames 2>/dev/null
  mapfile -t COMPREPLY < <(compgen -d -- "$cur")
}

# Files ending in .$1 (any file when $1 is empty), and the directories on the way to them.
_blocksim_files() {
  compopt -o filenames 2>/dev/null
  if [[ -n ${1-} ]]; then
    mapfile -t COMPREPLY < <(compgen -d -- "$cur"; compgen -f -X "!*.$1" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
  fi
}

# The block types, from the blocksim being completed.
_blocksim_types() {
  local types
  types=$("${COMP_WORDS[0]}" blocks --list 2>/dev/null | cut -f2)
  mapfile -t COMPREPLY < <(compgen -W "$types" -- "$cur")
}

)";

}  // namespace

std::string bash_completion() {
  std::vector<Str> commands;
  for (const auto& c : command_table()) commands.push_back(c.name);
  Str s = kBashPreamble;
  s += "_blocksim() {\n"
       "  local cur=${COMP_WORDS[COMP_CWORD]} prev=\n"
       "  (( COMP_CWORD > 0 )) && prev=${COMP_WORDS[COMP_CWORD-1]}\n"
       "  COMPREPLY=()\n"
       "  if (( COMP_CWORD == 1 )); then\n"
       "    _blocksim_words '" + join(commands) + " help --help -h --version'\n"
       "    return 0\n"
       "  fi\n"
       "  # Inside NAME=VALUE or A:B:N, which bash splits at = and : (COMP_WORDBREAKS): a free value.\n"
       "  [[ $cur == [=:]* || $prev == [=:] ]] && return 0\n"
       "  local opts\n"
       "  case ${COMP_WORDS[1]} in\n"
       "    help)\n"
       "      if [[ $prev == --format ]]; then\n"
       "        _blocksim_words '" + join(help_formats()) + "'\n"
       "      elif (( COMP_CWORD == 2 )); then\n"
       "        _blocksim_words '" + join(commands) + " --format'\n"
       "      fi\n"
       "      return 0 ;;\n";
  for (const auto& c : command_table()) {
    s += "    " + c.name + ")\n      case $prev in\n";
    std::vector<Str> names;
    std::vector<Str> free_values;
    for (const OptionSpec* row : options_of(c.name)) {
      const Str pattern = row->alias.empty() ? row->name : row->alias + "|" + row->name;
      if (!row->alias.empty()) names.push_back(row->alias);
      names.push_back(row->name);
      if (row->metavar.empty()) continue;
      const ValueCompletion v = value_completion(*row);
      if (v.kind == ValueCompletion::Kind::kNothing)
        free_values.push_back(pattern);
      else
        s += "        " + pattern + ") " + bash_action(v) + "; return 0 ;;\n";
    }
    if (!free_values.empty()) s += "        " + join(free_values, "|") + ") return 0 ;;\n";
    s += "      esac\n      opts='" + join(names) + "'\n";
    const ValueCompletion operand = operand_completion(c);
    if (operand.kind == ValueCompletion::Kind::kNothing)
      s += "      _blocksim_words \"$opts\" ;;\n";
    else
      s += "      if [[ $cur == -* ]]; then _blocksim_words \"$opts\"; else " +
           bash_action(operand) + "; fi ;;\n";
  }
  s += "  esac\n  return 0\n}\ncomplete -F _blocksim blocksim\n";
  return s;
}

std::string reference(const std::string& format) {
  if (format == "markdown") return markdown_reference();
  if (format == "man") return man_page();
  if (format == "bash") return bash_completion();
  return "";
}

std::vector<std::string> option_choices(const OptionSpec& row) {
  if (row.metavar.empty()) return {};
  if (row.metavar.find('|') != Str::npos) {  // the metavar lists them: cobot|arm
    std::vector<Str> choices;
    std::size_t i = 0;
    while (i <= row.metavar.size()) {
      const auto bar = std::min(row.metavar.find('|', i), row.metavar.size());
      choices.push_back(row.metavar.substr(i, bar - i));
      i = bar + 1;
    }
    if (std::all_of(choices.begin(), choices.end(), is_word)) return choices;
    return {};
  }
  std::vector<Str> tokens;
  std::istringstream in(row.help);
  for (Str t; in >> t;) tokens.push_back(t);
  for (std::size_t i = 0; i + 2 < tokens.size(); ++i) {
    if (tokens[i + 1] != "|") continue;
    Str first = tokens[i];
    while (!first.empty() && first.front() == '(') first.erase(0, 1);
    std::vector<Str> choices{first};
    std::size_t j = i + 1;
    for (; j + 1 < tokens.size() && tokens[j] == "|"; j += 2) {
      Str w = tokens[j + 1];
      while (!w.empty() && (w.back() == ',' || w.back() == ';' || w.back() == ':' ||
                            w.back() == '.' || w.back() == ')'))
        w.pop_back();
      choices.push_back(w);
    }
    if (std::all_of(choices.begin(), choices.end(), is_word)) return choices;
    return {};
  }
  return {};
}

ValueCompletion value_completion(const OptionSpec& row) {
  if (row.metavar.empty()) return {};
  if (auto words = option_choices(row); !words.empty()) {
    ValueCompletion c;
    c.kind = ValueCompletion::Kind::kWords;
    c.words = std::move(words);
    return c;
  }
  return completion_of_metavar(row.metavar);
}

ValueCompletion operand_completion(const CommandSpec& command) {
  if (command.operands.empty()) return {};
  if (command.operand_message.find("diagram") != Str::npos) {
    ValueCompletion c;
    c.kind = ValueCompletion::Kind::kFiles;
    c.extension = "xml";
    return c;
  }
  return completion_of_metavar(command.operands);
}

}  // namespace cli
