// The command line's one table (cli/options.h): every option row appears in `blocksim --help`
// and in the `blocksim COMMAND --help` of exactly the commands that take it, every command's
// options parse with a typical value, and an option given to a command that does not take it
// is refused naming the commands that do.

#include <doctest/doctest.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli/options.h"
#include "tests/support/shell.h"

namespace {

tests::ShellResult blocksim(const std::string& args) {
  return tests::run_shell(std::string(BLOCKSIM_EXE) + " " + args);
}

// How a help line starts for a row: "  -o, --out DIR" (written here, not taken from the code).
std::string lead(const cli::OptionSpec& row) {
  return "  " + (row.alias.empty() ? "" : row.alias + ", ") + row.name +
         (row.metavar.empty() ? "" : " " + row.metavar);
}

// The option leads a help text lists: its lines that start with "  -", up to the two spaces
// (or the end of the line) before the description.
std::set<std::string> leads_in(const std::string& help) {
  std::set<std::string> out;
  std::istringstream in(help);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("  -", 0) != 0) continue;
    const auto gap = line.find("  ", 2);
    out.insert(gap == std::string::npos ? line : line.substr(0, gap));
  }
  return out;
}

// A value each metavar accepts.
const std::map<std::string, std::string> kSample{
    {"PATH=VALUE", "a=1"}, {"DIR", "d"},         {"FILE", "f.png"},   {"NAME", "n"},
    {"F", "both"},         {"SIZE", "2G"},       {"ADDR[=NAME]", "x.y=z"}, {"ID", "b"},
    {"T", "1"},            {"S", "rk4"},         {"R", "1e-6"},       {"A", "1e-9"},
    {"H", "0.01"},         {"P", "auto"},        {"L", "dense"},      {"PATH=VALUES", "a=1,2"},
    {"NAME=EXPR", "m=final(x)"}, {"N", "2"},     {"K/N", "1/2"},      {"COLUMN", "x"},
    {"TEXT", "t"},         {"ADDR", "x.y"},      {"A:B:N", "-1:2:50"},
    {"ID=V", "b=1"},       {"ADDR=V", "x.y=[1, 2]"}, {"OP.json", "op.json"},
    {"LIST", "mp4,html"},  {"cobot|arm", "cobot"}, {"EXPERIMENT.xml", "e.xml"},
    {"FACTOR", "0.5"},     {"SECONDS", "1"},     {"WxH", "640x360"},  {"NAME=VALUE", "l=l_hat"},
};

// argv of `blocksim COMMAND` with its operand and required options, then `extra`.
std::vector<std::string> base_args(const cli::CommandSpec& c) {
  std::vector<std::string> a{"blocksim", c.name};
  if (c.kind == cli::Operands::kOne || c.kind == cli::Operands::kMany) a.push_back("operand");
  for (const auto& row : cli::option_table())
    if (!row.required.empty() &&
        std::find(row.commands.begin(), row.commands.end(), c.name) != row.commands.end()) {
      a.push_back(row.name);
      a.push_back(kSample.at(row.metavar));
    }
  return a;
}

cli::Options parse(std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  return cli::parse(static_cast<int>(argv.size()), argv.data());
}

std::string usage_error(const std::vector<std::string>& args) {
  try {
    parse(args);
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

bool takes(const cli::OptionSpec& row, const std::string& command) {
  return std::find(row.commands.begin(), row.commands.end(), command) != row.commands.end();
}

}  // namespace

TEST_CASE("options table: every command it names exists, no command has one option twice") {
  std::set<std::string> commands;
  for (const auto& c : cli::command_table()) commands.insert(c.name);
  CHECK(commands.size() == 16);
  std::set<std::pair<std::string, std::string>> seen;  // (command, spelling)
  for (const auto& row : cli::option_table()) {
    CAPTURE(row.name);
    CHECK(row.name.rfind("--", 0) == 0);
    CHECK_FALSE(row.help.empty());
    CHECK(static_cast<bool>(row.apply));
    CHECK_FALSE(row.commands.empty());
    for (const auto& c : row.commands) {
      CAPTURE(c);
      CHECK(commands.count(c) == 1);
      CHECK(seen.insert({c, row.name}).second);
      if (!row.alias.empty()) CHECK(seen.insert({c, row.alias}).second);
    }
  }
}

TEST_CASE("blocksim --help lists every command and every option row") {
  const auto r = blocksim("--help");
  REQUIRE(r.status == 0);
  for (const auto& c : cli::command_table()) {
    CAPTURE(c.name);
    CHECK(r.out.find("\n  " + c.name + " ") != std::string::npos);
    CHECK(r.out.find(c.summary.substr(0, 30)) != std::string::npos);
  }
  const std::set<std::string> listed = leads_in(r.out);
  for (const auto& row : cli::option_table()) {
    CAPTURE(lead(row));
    CHECK(listed.count(lead(row)) == 1);
  }
  CHECK(listed.count("  --figures DIR") == 1);  // was missing from the help
}

TEST_CASE("blocksim COMMAND --help lists exactly that command's options, exit 0") {
  for (const auto& c : cli::command_table()) {
    CAPTURE(c.name);
    const auto r = blocksim(c.name + " --help");
    CHECK(r.status == 0);
    CHECK(r.out.rfind("usage: blocksim " + c.name, 0) == 0);
    CHECK(r.out.find(c.summary) != std::string::npos);
    std::set<std::string> expected;
    for (const auto& row : cli::option_table())
      if (takes(row, c.name)) expected.insert(lead(row));
    CHECK(leads_in(r.out) == expected);
    CHECK(blocksim("help " + c.name).out == r.out);
  }
  // run's help shows run's --out, not sweep's or plot's; nothing of sweep
  const auto run = blocksim("run --help");
  CHECK(run.out.find("--out DIR") != std::string::npos);
  CHECK(run.out.find("--vary") == std::string::npos);
  CHECK(run.out.find("--figures DIR") != std::string::npos);
}

TEST_CASE("every command's options parse, and given to another command they are refused") {
  for (const auto& c : cli::command_table()) {
    for (const auto& row : cli::option_table()) {
      if (row.name == "--help") continue;
      CAPTURE(c.name);
      CAPTURE(row.name);
      std::vector<std::string> args = base_args(c);
      args.push_back(row.name);
      if (!row.metavar.empty()) {
        REQUIRE_MESSAGE(kSample.count(row.metavar) == 1, "no sample value for " << row.metavar);
        args.push_back(kSample.at(row.metavar));
      }
      const bool taken = std::any_of(cli::option_table().begin(), cli::option_table().end(),
                                     [&](const cli::OptionSpec& r) {
                                       return r.name == row.name && takes(r, c.name);
                                     });
      if (taken) {
        CHECK(usage_error(args) == "(no error)");
        if (!row.alias.empty()) {
          args[args.size() - (row.metavar.empty() ? 1 : 2)] = row.alias;
          CHECK(usage_error(args) == "(no error)");
        }
      } else {
        CHECK(usage_error(args).find(row.name + " is an option of ") == 0);
      }
    }
  }
}

TEST_CASE("options: the values reach the Options fields") {
  const cli::Options o =
      parse({"blocksim", "run", "f.xml", "--include-path", "lib", "--max-output", "1.5K",
             "--t-end", "3", "-o", "out", "-q"});
  CHECK(o.include_paths == std::vector<std::string>{"lib"});
  // exact: 1.5 * 1024 and 3 are binary fractions
  CHECK(o.max_output_bytes.value_or(-1) == 1536.0);
  CHECK(o.settings.t_end.value_or(-1) == 3.0);
  CHECK(o.out == "out");
  CHECK(o.quiet);
  const cli::Options p = parse({"blocksim", "plot", "a.csv", "b.csv", "--y", "x", "-o", "f.svg",
                                "--xlabel", "time [s]", "--ylabel", "x [m]"});
  CHECK(p.files == std::vector<std::string>{"a.csv", "b.csv"});
  CHECK(p.xlabel == "time [s]");
  CHECK(p.ylabel == "x [m]");
  CHECK(parse({"blocksim", "sweep", "f.xml", "--vary", "a=1", "--out", "d", "--max-output", "0"})
            .max_output_bytes == 0.0);
  CHECK(parse({"blocksim", "params", "f.xml", "--include-path", "lib"}).include_paths.size() == 1);
  CHECK(parse({"blocksim", "sweep", "f.xml", "--vary", "a=1", "--out", "d", "--include-path",
               "lib"}).include_paths == std::vector<std::string>{"lib"});
  CHECK(parse({"blocksim", "run", "f.xml", "--max-output", "2G"}).max_output_bytes ==
        2.0 * 1024 * 1024 * 1024);
  for (const std::string bad : {"-1", "5X", "M", "", "1e999", "12MB"}) {
    CAPTURE(bad);
    CHECK(usage_error({"blocksim", "run", "f.xml", "--max-output", bad}) ==
          "--max-output expects a size such as 500M or 2G, got '" + bad + "'");
  }
}

TEST_CASE("options: a misspelt option gets the closest one of its command") {
  CHECK(usage_error({"blocksim", "run", "f.xml", "--t_end", "5"}) ==
        "unknown option '--t_end' (did you mean '--t-end'?)");
  CHECK(usage_error({"blocksim", "sweep", "f.xml", "--vray", "a=1"}) ==
        "unknown option '--vray' (did you mean '--vary'?)");
  CHECK(usage_error({"blocksim", "run", "f.xml", "--frobnicate"}) ==
        "unknown option '--frobnicate'");
  // only the command's own options are suggested: --force is rerun's
  CHECK(usage_error({"blocksim", "run", "f.xml", "--forse"}) == "unknown option '--forse'");
  CHECK(usage_error({"blocksim", "run", "f.xml", "--t-end=5"}) ==
        "unknown option '--t-end=5': give the value after a space (--t-end 5)");
  CHECK(usage_error({"blocksim", "sweep", "f.xml", "--vary", "a=1", "--out", "d", "--figures",
                     "x"}) == "--figures is an option of run and rerun; sweep writes no figures");
  CHECK(usage_error({"blocksim", "blocks", "--include-path", "x"}) ==
        "--include-path is an option of run, check, graph, params, rerun, draw, animate, sweep, report, linearize, bode, poles and trim");
  const auto r = blocksim("run --t_end 5");
  CHECK(r.status == 2);
  CHECK(r.out.find("usage: blocksim run FILE [options]\nrun 'blocksim run --help' for its "
                   "options") != std::string::npos);
}

TEST_CASE("options: --animations, --animation-format and animate's options reach the Options") {
  const cli::Options r = parse({"blocksim", "run", "f.xml", "--animations", "a",
                                "--animation-format", "html,gif,html"});
  CHECK(r.animations == "a");
  CHECK(r.animation_formats == std::vector<std::string>{"html", "gif"});  // each once, in order
  CHECK(parse({"blocksim", "rerun", "r.json", "--animations", "a"}).animations == "a");
  const cli::Options a =
      parse({"blocksim", "animate", "run.csv", "--kind", "arm", "--from", "e.xml", "--id", "x",
             "--fps", "12", "--column", "q=q_ref", "--speed", "0.5", "--trail", "2", "--size",
             "320X180", "-o", "a.mp4"});
  CHECK(a.file == "run.csv");
  CHECK(a.anim_kind == "arm");
  CHECK(a.anim_from == "e.xml");
  CHECK(a.anim_id == "x");
  CHECK(a.out == "a.mp4");
  CHECK(a.anim_overrides == std::vector<std::pair<std::string, std::string>>{
                                {"fps", "12"}, {"q", "q_ref"}, {"speed", "0.5"},
                                {"trail", "2"}, {"size", "320X180"}});
  CHECK(usage_error({"blocksim", "animate", "r.csv", "-o", "a.mp4"}) == "animate needs --kind cobot|arm");
  CHECK(usage_error({"blocksim", "animate", "r.csv", "--kind", "cobot"}) ==
        "animate needs -o FILE.mp4 (or .gif, .html)");
  CHECK(usage_error({"blocksim", "animate", "r.csv", "--kind", "robot", "-o", "a.mp4"}) ==
        "--kind expects cobot or arm, got 'robot'");
  for (const std::string bad : {"0", "-1"}) {
    CAPTURE(bad);
    CHECK(usage_error({"blocksim", "animate", "r.csv", "--kind", "cobot", "-o", "a.mp4", "--speed",
                       bad}) == "--speed expects a number > 0, got '" + bad + "'");
  }
  for (const std::string bad : {"640", "640x", "x360", "15x360", "7681x360", "640x4321", " 640x360",
                                "640x 360", "+640x360", "99999999x360"}) {
    CAPTURE(bad);
    CHECK(usage_error({"blocksim", "animate", "r.csv", "--kind", "cobot", "-o", "a.mp4", "--size",
                       bad}) == "--size expects WxH with 16 <= W <= 7680 and 16 <= H <= 4320 "
                                "(e.g. 640x360), got '" + bad + "'");
  }
  CHECK(usage_error({"blocksim", "animate", "r.csv", "--kind", "cobot", "-o", "a.mp4", "--column",
                     "l"}) == "--column expects NAME=VALUE (an attribute of <animation>, e.g. "
                              "l=l_hat), got 'l'");
  CHECK(usage_error({"blocksim", "animate", "r.csv", "--kind", "cobot", "-o", "a.mp4", "--column",
                     "id=x"}) == "--column id=x: the animation's id is given with --id");
  for (const std::string bad : {"", "mp4,", "png", "mp4,,html", "MP4"}) {
    CAPTURE(bad);
    CHECK(usage_error({"blocksim", "run", "f.xml", "--animation-format", bad}) ==
          "--animation-format expects a comma-separated list of mp4, gif and html (e.g. "
          "mp4,html), got '" + bad + "'");
  }
  CHECK(usage_error({"blocksim", "sweep", "f.xml", "--vary", "a=1", "--out", "d", "--animations",
                     "x"}) == "--animations is an option of run and rerun; sweep writes no animations");
}
