// The command-line reference (cli/reference.h): docs/cli.md, the manual page and the bash
// completion are rendered from the option table that `blocksim --help` prints, so every option
// the parser accepts is in each of them and says the same words. To regenerate docs/cli.md
// after changing the table: BLOCKSIM_UPDATE_DOCS=1 build/tests/cli_tests -tc="docs/cli.md*"

#include <doctest/doctest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/options.h"
#include "cli/reference.h"
#include "tests/support/run_diagram.h"
#include "tests/support/shell.h"

namespace fs = std::filesystem;

namespace {

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

// A file in a folder of this test process's own, removed with it.
struct TempDir {
  fs::path dir = fs::temp_directory_path() /
                 ("blocksim_reference_test_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(dir); }
  ~TempDir() { fs::remove_all(dir); }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    return dir / name;
  }
};

// How the help texts write an option (written here from the row, not taken from the code).
std::string lead(const cli::OptionSpec& row) {
  return (row.alias.empty() ? "" : row.alias + ", ") + row.name +
         (row.metavar.empty() ? "" : " " + row.metavar);
}

std::vector<std::string> table_leads(const std::string& command) {
  std::vector<std::string> out;
  for (const auto& row : cli::option_table())
    if (std::find(row.commands.begin(), row.commands.end(), command) != row.commands.end())
      out.push_back(lead(row));
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' ');
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(' ') - a + 1);
}

// Runs of spaces as one.
std::string squeeze(const std::string& s) {
  std::string out;
  for (const char ch : s)
    if (!(ch == ' ' && !out.empty() && out.back() == ' ')) out += ch;
  return trim(out);
}

// Markdown text as it reads: "\<" is "<".
std::string md_plain(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '\\' && i + 1 < s.size() && std::ispunct(static_cast<unsigned char>(s[i + 1])))
      ++i;
    out += s[i];
  }
  return out;
}

// The text of the section "## <name>" of a Markdown page, up to the next "## " heading.
std::string md_section(const std::string& page, const std::string& name) {
  const std::string head = "\n## " + name + "\n";
  const auto at = page.find(head);
  if (at == std::string::npos) return "";
  const auto end = page.find("\n## ", at + head.size());
  return page.substr(at + head.size(), end == std::string::npos ? std::string::npos
                                                                : end - at - head.size());
}

// What a command's help says: its synopsis, its summary and its options (lead, description).
struct CommandText {
  std::string synopsis, summary;
  std::vector<std::pair<std::string, std::string>> options;
};

// From `blocksim COMMAND --help`: "usage: SYNOPSIS", the summary, "options:", then one entry
// per option: "  LEAD  DESCRIPTION" (or the lead alone on its line) and the description's
// wrapped lines, indented.
CommandText parse_help(const std::string& help) {
  CommandText t;
  const auto lines = lines_of(help);
  if (lines.size() < 4) return t;
  if (lines[0].rfind("usage: ", 0) == 0) t.synopsis = lines[0].substr(7);
  t.summary = lines[1];
  for (std::size_t i = 4; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.rfind("  -", 0) == 0) {
      const auto gap = line.find("  ", 2);
      t.options.emplace_back(line.substr(2, gap == std::string::npos ? std::string::npos
                                                                     : gap - 2),
                             gap == std::string::npos ? "" : trim(line.substr(gap)));
    } else if (!t.options.empty()) {
      auto& d = t.options.back().second;
      d += (d.empty() ? "" : " ") + trim(line);
    }
  }
  for (auto& [l, d] : t.options) d = squeeze(d);
  return t;
}

// From a command's section of docs/cli.md: the synopsis in its ```text block, the summary (the
// paragraph after it), and the options, one bullet each: "- `LEAD`: DESCRIPTION".
CommandText parse_md(const std::string& section) {
  CommandText t;
  const auto lines = lines_of(section);
  std::size_t i = 0;
  while (i < lines.size() && lines[i] != "```text") ++i;
  if (i + 2 >= lines.size()) return t;
  t.synopsis = lines[i + 1];
  i += 3;  // the synopsis and the closing fence
  while (i < lines.size() && lines[i].empty()) ++i;
  if (i < lines.size()) t.summary = md_plain(lines[i]);
  for (; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.rfind("- `", 0) != 0) continue;
    const auto close = line.find("`: ", 3);
    if (close == std::string::npos) continue;
    t.options.emplace_back(line.substr(3, close - 3), squeeze(md_plain(line.substr(close + 3))));
  }
  return t;
}

// The manual page as a terminal shows it, without bold or underlining.
std::string man_text(const fs::path& page) {
  return tests::run_shell("groff -man -Tascii -P-cbou " + page.string()).out;
}

// Each command's option leads in the rendered manual page: the lines "       -..." of its
// subsection ("   run", up to the next subsection or section).
std::map<std::string, std::vector<std::string>> man_leads(const std::string& text) {
  std::set<std::string> commands;
  for (const auto& c : cli::command_table()) commands.insert(c.name);
  std::map<std::string, std::vector<std::string>> out;
  std::string current;
  for (const auto& line : lines_of(text)) {
    if (line.rfind("   ", 0) == 0 && line.size() > 3 && line[3] != ' ') {
      current = commands.count(line.substr(3)) ? line.substr(3) : "";
      if (!current.empty()) out[current];
      continue;
    }
    if (!line.empty() && line[0] != ' ') {  // a section heading
      current.clear();
      continue;
    }
    if (!current.empty() && line.rfind("       -", 0) == 0) out[current].push_back(trim(line));
  }
  return out;
}

// What the bash completion offers for the words of each line of `lines` (the last word being
// completed; '' for an empty one): "<line index> <word>" per offer.
std::map<std::size_t, std::vector<std::string>> complete(const fs::path& script,
                                                         const std::vector<std::string>& lines) {
  std::string sh = "source " + script.string() + "\n";
  for (std::size_t i = 0; i < lines.size(); ++i)
    sh += "COMP_WORDS=(" + lines[i] + "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); COMPREPLY=(); "
          "_blocksim; for w in \"${COMPREPLY[@]}\"; do echo \"" + std::to_string(i) +
          " $w\"; done\n";
  TempDir tmp;
  const fs::path file = tmp.write("complete.sh", sh);
  const auto r = tests::run_shell("bash " + file.string());
  std::map<std::size_t, std::vector<std::string>> out;
  for (const auto& line : lines_of(r.out)) {
    const auto sp = line.find(' ');
    if (sp == std::string::npos) continue;
    out[std::stoul(line.substr(0, sp))].push_back(line.substr(sp + 1));
  }
  return out;
}

std::vector<std::string> sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

TEST_CASE("docs/cli.md is the reference the option table generates") {
  const std::string path = tests::source_path("docs/cli.md");
  const std::string expected = cli::markdown_reference();
  if (const char* update = std::getenv("BLOCKSIM_UPDATE_DOCS"); update && *update == '1')
    std::ofstream(path, std::ios::binary) << expected;
  const std::string actual = tests::read_file(path);
  REQUIRE_MESSAGE(!actual.empty(), path << " is missing");
  CHECK_MESSAGE(actual == expected,
                "docs/cli.md is stale: regenerate it (see the top of this test's file)");
}

TEST_CASE("blocksim help --format prints the three references, and refuses another format") {
  CHECK(blocksim("help --format markdown").out == cli::markdown_reference());
  CHECK(blocksim("help --format man").out == cli::man_page());
  CHECK(blocksim("help --format bash").out == cli::bash_completion());

  const auto unknown = blocksim("help --format pdf");
  CHECK(unknown.status == 2);
  CHECK(unknown.out.find("blocksim: help --format expects markdown, man or bash, got 'pdf'") !=
        std::string::npos);
  const auto missing = blocksim("help --format");
  CHECK(missing.status == 2);
  CHECK(missing.out.find("blocksim: --format needs a value") != std::string::npos);
  const auto extra = blocksim("help --format man run");
  CHECK(extra.status == 2);
  CHECK(extra.out.find("blocksim: unexpected argument 'run'") != std::string::npos);
  // `help COMMAND` is as before.
  CHECK(blocksim("help run").out == cli::command_help("run"));
}

TEST_CASE("every command and every option it takes are in docs/cli.md, the manual page and the "
          "completion") {
  TempDir tmp;
  const std::string md = cli::markdown_reference();
  const fs::path page = tmp.write("blocksim.1", cli::man_page());
  const fs::path script = tmp.write("blocksim.bash", cli::bash_completion());
  const auto man = man_leads(man_text(page));

  std::vector<std::string> lines{"blocksim ''"};
  for (const auto& c : cli::command_table()) lines.push_back("blocksim " + c.name + " -");
  const auto offered = complete(script, lines);

  std::vector<std::string> commands;
  for (const auto& c : cli::command_table()) commands.push_back(c.name);
  for (const char* meta : {"help", "--help", "-h", "--version"}) commands.push_back(meta);
  CHECK(sorted(offered.count(0) ? offered.at(0) : std::vector<std::string>{}) == sorted(commands));

  for (std::size_t i = 0; i < cli::command_table().size(); ++i) {
    const auto& c = cli::command_table()[i];
    CAPTURE(c.name);
    const std::vector<std::string> leads = table_leads(c.name);
    REQUIRE(!leads.empty());  // --help at least

    std::vector<std::string> md_leads;
    for (const auto& [l, d] : parse_md(md_section(md, c.name)).options) md_leads.push_back(l);
    CHECK(md_leads == leads);
    CHECK(md.find("| [`" + c.name) != std::string::npos);  // the table of commands

    REQUIRE(man.count(c.name));
    CHECK(man.at(c.name) == leads);

    std::vector<std::string> names;  // every spelling: `-o` and `--out`
    for (const auto& row : cli::option_table())
      if (cli::takes_option(row, c.name)) {
        names.push_back(row.name);
        if (!row.alias.empty()) names.push_back(row.alias);
      }
    const auto got = offered.count(i + 1) ? offered.at(i + 1) : std::vector<std::string>{};
    CHECK(sorted(got) == sorted(names));
  }
}

TEST_CASE("each command's --help says what its section of docs/cli.md says") {
  const std::string md = cli::markdown_reference();
  for (const auto& c : cli::command_table()) {
    CAPTURE(c.name);
    const auto r = blocksim(c.name + " --help");
    REQUIRE(r.status == 0);
    const CommandText help = parse_help(r.out);
    const CommandText doc = parse_md(md_section(md, c.name));
    CHECK(!help.options.empty());
    CHECK(doc.synopsis == help.synopsis);
    CHECK(doc.summary == help.summary);
    CHECK(doc.options == help.options);
  }
}

TEST_CASE("the manual page renders without warnings") {
  TempDir tmp;
  const fs::path page = tmp.write("blocksim.1", cli::man_page());
  // -ww: every warning; -z: no output, only the diagnostics.
  const auto r = tests::run_shell("groff -man -ww -z " + page.string());
  CHECK(r.status == 0);
  CHECK_MESSAGE(r.out.empty(), r.out);
  const std::string text = man_text(page);
  CHECK(text.find("blocksim - simulate, analyse and draw block diagrams") != std::string::npos);
  CHECK(text.find("EXIT STATUS") != std::string::npos);
  // The forms outside the table: help --format and its values.
  CHECK(text.find("blocksim help --format markdown|man|bash") != std::string::npos);
  CHECK(text.find("130") != std::string::npos);  // the exit statuses of blocksim --help
}

TEST_CASE("an option whose help lists its values completes to them, and the parser takes each") {
  const cli::OptionSpec* run_format = cli::find_option("--format", "run");
  const cli::OptionSpec* lin_format = cli::find_option("--format", "linearize");
  const cli::OptionSpec* restart = cli::find_option("--restart", "run");
  REQUIRE(run_format);
  REQUIRE(lin_format);
  REQUIRE(restart);
  using V = std::vector<std::string>;
  CHECK(cli::option_choices(*run_format) == V{"csv", "mat", "both"});
  CHECK(cli::option_choices(*lin_format) == V{"json", "mat", "both"});
  CHECK(cli::option_choices(*restart) == V{"always", "reuse", "auto"});
  CHECK(cli::option_choices(*cli::find_option("--t-end", "run")).empty());
  CHECK(cli::option_choices(*cli::find_option("--quiet", "run")).empty());  // a flag

  TempDir tmp;
  const fs::path script = tmp.write("blocksim.bash", cli::bash_completion());
  std::vector<std::string> lines;
  std::vector<std::pair<const cli::OptionSpec*, std::string>> asked;
  for (const auto& row : cli::option_table()) {
    const auto choices = cli::option_choices(row);
    if (choices.empty()) continue;
    for (const auto& v : choices) {  // each value is one the option accepts
      CAPTURE(row.name);
      CAPTURE(v);
      cli::Options o;
      CHECK_NOTHROW(row.apply(o, row.name, v));
    }
    for (const auto& c : row.commands) {
      lines.push_back("blocksim " + c + " " + row.name + " ''");
      asked.emplace_back(&row, c);
    }
  }
  REQUIRE(lines.size() >= 4);
  const auto offered = complete(script, lines);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    CAPTURE(lines[i]);
    const auto got = offered.count(i) ? offered.at(i) : std::vector<std::string>{};
    CHECK(sorted(got) == sorted(cli::option_choices(*asked[i].first)));
  }
}

TEST_CASE("what the completion offers follows the metavar, for options the table may gain") {
  using K = cli::ValueCompletion::Kind;
  const auto option = [](const std::string& metavar, const std::string& help) {
    cli::OptionSpec row;
    row.name = "--new";
    row.metavar = metavar;
    row.help = help;
    return row;
  };
  const auto choices = cli::value_completion(option("cobot|arm", "the robot"));
  CHECK(choices.kind == K::kWords);
  CHECK(choices.words == std::vector<std::string>{"cobot", "arm"});
  const auto listed = cli::value_completion(option("F", "(a | b-c | d_e) the style"));
  CHECK(listed.kind == K::kWords);
  CHECK(listed.words == std::vector<std::string>{"a", "b-c", "d_e"});
  CHECK(cli::value_completion(option("X", "x | y/z")).kind == K::kNothing);  // not words
  CHECK(cli::value_completion(option("DIR", "a folder")).kind == K::kDirectories);
  CHECK(cli::value_completion(option("DIR...", "folders")).kind == K::kDirectories);
  const auto any = cli::value_completion(option("FILE", "a file"));
  CHECK(any.kind == K::kFiles);
  CHECK(any.extension.empty());
  const auto xml = cli::value_completion(option("EXPERIMENT.xml", "a diagram"));
  CHECK(xml.kind == K::kFiles);
  CHECK(xml.extension == "xml");
  CHECK(cli::value_completion(option("N", "a number")).kind == K::kNothing);
  CHECK(cli::value_completion(option("", "a flag")).kind == K::kNothing);

  cli::CommandSpec command;
  command.name = "new";
  command.operands = "RUN.csv";
  command.operand_message = "a run's RUN.csv";
  const auto csv = cli::operand_completion(command);
  CHECK(csv.kind == K::kFiles);
  CHECK(csv.extension == "csv");
  command.operands = "FILE";
  command.operand_message = "a diagram FILE";
  CHECK(cli::operand_completion(command).extension == "xml");
  command.operands = "[TYPE]";
  command.operand_message = "";
  CHECK(cli::operand_completion(command).kind == K::kBlockTypes);
  command.operands = "";
  command.kind = cli::Operands::kNone;
  CHECK(cli::operand_completion(command).kind == K::kNothing);
}
