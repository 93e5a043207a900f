#pragma once
// Command-line options of `blocksim` and the hooks through which domain features (figures,
// check warnings) join the run and check commands.

#include <atomic>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/analysis/trim.h"
#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"
#include "engine/running/simulation.h"

namespace cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  /// The command whose arguments were wrong ("" before a command is known): the usage that
  /// follows the message is that command's.
  std::string command;
};

struct Options {
  std::string command;  ///< a command of command_table(), or help | version
  std::string help_command;  ///< command "help": the command asked about ("" for all)
  std::string help_format;   ///< `help --format F`: the reference as F (help_formats()), or ""
  std::string file;     ///< diagram file (or block type for `blocks`)
  std::optional<std::string> out;
  std::optional<std::string> figures;  ///< --figures DIR
  std::optional<std::string> animations;  ///< run --animations DIR
  /// run --animation-format LIST: the formats --animations writes (empty: mp4 and html)
  std::vector<std::string> animation_formats;
  std::optional<std::string> anim_kind;  ///< animate --kind cobot | arm
  std::optional<std::string> anim_from;  ///< animate --from EXPERIMENT.xml
  std::optional<std::string> anim_id;    ///< animate --id ID
  /// animate --fps, --speed, --trail, --size and --column NAME=VALUE, in order: attributes of
  /// the <animation> that replace the declared (or default) ones
  std::vector<std::pair<std::string, std::string>> anim_overrides;
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<std::pair<std::string, std::string>> logs;  ///< address, name
  std::vector<std::string> include_paths;  ///< --include-path DIR (repeatable)
  std::vector<std::string> plugins;        ///< --plugin FILE (repeatable)
  engine::SimSettings settings;                            ///< CLI overrides
  bool quiet = false;
  bool list = false;  ///< blocks --list: one line per type
  std::optional<std::string> run_name;  ///< --run-name NAME: base name of the result files
  std::string format = "csv";           ///< --format csv | mat | both
  std::vector<std::string> log_states;  ///< --log-state ID (repeatable)
  bool force = false;                   ///< rerun --force: run even if a file changed
  std::optional<int> depth;  ///< draw --depth N: subsystems nested deeper are one box
  std::vector<std::string> files;   ///< plot: the run CSV files
  std::optional<std::string> x;     ///< plot --x COLUMN
  std::vector<std::string> ys;      ///< plot --y COLUMN (repeatable)
  std::vector<std::string> labels;  ///< plot --label TEXT (one per CSV)
  std::optional<std::string> title; ///< plot --title TEXT
  std::optional<std::string> xlabel;  ///< plot --xlabel TEXT
  std::optional<std::string> ylabel;  ///< plot --ylabel TEXT
  /// --max-output SIZE (run, rerun, sweep): cap on a run's estimated output size in bytes
  /// (0: no cap).
  std::optional<double> max_output_bytes;
  std::vector<std::string> varies;   ///< sweep --vary PATH=VALUES (repeatable)
  std::vector<std::string> metrics;  ///< sweep --metric NAME=EXPR (repeatable)
  bool zip = false;                  ///< sweep --zip
  int jobs = 1;                      ///< sweep --jobs N (0: hardware threads)
  std::optional<std::pair<int, int>> shard;  ///< sweep --shard K/N (1-based K)
  std::vector<std::string> facts;   ///< report --facts FILE (repeatable)
  std::optional<std::string> report_file;  ///< report --report-file FILE: what it covers
  std::optional<int> report_jobs;   ///< report --jobs N: experiments run at a time
  std::vector<std::string> lin_inputs;   ///< linearize --input ADDR (repeatable)
  std::vector<std::string> lin_outputs;  ///< linearize --output ADDR (repeatable)
  std::optional<double> at;              ///< linearize --at T
  std::string lin_format = "json";       ///< linearize --format json | mat | both
  /// bode --w A:B:N: N frequencies log-spaced from 10^A to 10^B rad/s
  struct WGrid {
    double a = 0.0, b = 0.0;
    int n = 0;
  };
  std::optional<WGrid> w_grid;
  std::optional<std::string> loop;  ///< bode --loop ADDR
  std::optional<std::string> at_op;      ///< linearize --at OP.json (an operating point)
  std::vector<engine::TrimFix> fix_states;   ///< trim --fix-state ID=V (repeatable)
  std::vector<engine::TrimFix> fix_inputs;   ///< trim --fix-input ADDR=V (repeatable)
  std::vector<engine::TrimFix> fix_outputs;  ///< trim --fix-output ADDR=V (repeatable)
  std::optional<double> trim_tolerance;      ///< trim --tolerance R
  std::optional<std::string> initial;        ///< run --initial OP.json
  std::optional<double> sample_time;     ///< linearize --sample-time H
  std::vector<std::string> argv;
};

/// Parse argv; throws UsageError with a precise message. `blocksim COMMAND --help` (or -h,
/// or `blocksim help COMMAND`) gives command "help" with help_command set.
Options parse(int argc, char** argv);

// ---- the command and option tables ----------------------------------------------------------
// The one description of the command line: the parser, `blocksim --help`, `blocksim COMMAND
// --help`, the "is an option of" errors and the suggestions for a misspelt option all come
// from these two tables (and so can a manual page or documentation generator).

/// What a command takes besides its options.
enum class Operands {
  kNone,      ///< nothing (report)
  kOptional,  ///< at most one (blocks [TYPE])
  kOne,       ///< exactly one (run FILE)
  kMany,      ///< one or more (plot RUN.csv...)
};

struct CommandSpec {
  std::string name;      ///< "run"
  std::string operands;  ///< as in the synopsis: "FILE", "[TYPE]", "RUN.csv...", ""
  Operands kind = Operands::kOne;
  /// kOne/kMany: what is missing ("run needs <this>"); kNone: what is refused ("report takes
  /// no <this>").
  std::string operand_message;
  std::string summary;  ///< one line
};

struct OptionSpec {
  std::string name;     ///< "--out"
  std::string alias;    ///< "-o", or ""
  std::string metavar;  ///< "DIR"; "" for a flag that takes no value
  /// The commands that take the option with this meaning. The same name may have several rows
  /// (--out is a DIR for run, a FILE for graph), never two for one command.
  std::vector<std::string> commands;
  std::string help;  ///< one or more sentences (wrapped when printed)
  bool repeatable = false;
  /// Non-empty: the option is required by its commands; the object of the message when it is
  /// missing ("sweep needs <this>", e.g. "--out DIR").
  std::string required;
  /// (command, reason) appended to the "is an option of" error for that command.
  std::vector<std::pair<std::string, std::string>> refusals;
  /// Store the value (or the flag) in the options; `flag` is the spelling given (for
  /// messages). Throws UsageError for a value it does not accept.
  void (*apply)(Options& o, const std::string& flag, const std::string& value) = nullptr;
};

/// Every command, in the order of `blocksim --help`.
const std::vector<CommandSpec>& command_table();
/// Every option row, in the order of the help texts.
const std::vector<OptionSpec>& option_table();
/// The command of that name, or nullptr.
const CommandSpec* find_command(const std::string& name);
/// The row of the option spelt `spelling` (name or alias) that `command` takes, or nullptr.
const OptionSpec* find_option(const std::string& spelling, const std::string& command);

/// `blocksim --help`: every command and every option (with the commands that take it).
std::string help_text();
/// `blocksim COMMAND --help`: the command's synopsis, summary and options.
std::string command_help(const std::string& command);
/// After a usage error: the synopsis of `command` and where its options are listed, or the
/// list of commands when `command` is "" or unknown.
std::string short_usage(const std::string& command);

// ---- what the reference generators read (cli/reference.h) ------------------------------------

/// Does `command` take the option of this row?
bool takes_option(const OptionSpec& row, const std::string& command);
/// How the help texts write the option, without their indent: "-o, --out DIR".
std::string option_usage(const OptionSpec& row);
/// The option's description as the help texts print it: its help, then "(repeatable)" and
/// "(required)" when they apply.
std::string option_description(const OptionSpec& row);
/// The synopsis of `blocksim COMMAND --help`: "blocksim sweep FILE --vary PATH=VALUES... --out
/// DIR [options]".
std::string command_synopsis(const CommandSpec& command);
/// The exit-status paragraph at the end of `blocksim --help` (without "exit status: ").
std::string exit_status_text();
/// The formats of `blocksim help --format F`: markdown, man, bash.
const std::vector<std::string>& help_formats();

/// The run's name: the base name of its result files (`base` is DIR/<run name>, the file stem
/// or the name given with --run-name).
std::string run_name_of(const std::string& base);

/// Where a run's figures go: <--figures DIR>/<run name>/, so no run overwrites another's.
std::string figure_dir(const Options& o, const std::string& base);

/// Where a run's animations go: <--animations DIR>/<run name>/, as figure_dir.
std::string animation_dir(const Options& o, const std::string& base);

/// After compile, before the run: validate what the run will need (figure columns).
void before_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram& cd);

/// After a run (complete or not) and after the CSV/JSON are written: render figures etc.
void after_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram& cd,
               const engine::RunResult& r, const std::string& base);

/// After after_run (the CSV and JSON written): with --animations, every <animation> of the
/// diagram in every --animation-format, from the run's kept log or its CSV read back. One line
/// per file written on stdout unless --quiet. Returns 0; 1 when a render failed (each failure
/// said on stderr, the other files still written); 130 when `stop` was set (before or during a
/// render: the file being rendered is not left, the rest are not started).
int render_animations(const Options& o, const engine::Diagram& d, const engine::RunResult& r,
                      const std::string& base, const std::atomic<bool>* stop);

/// Extra warnings for `blocksim check`.
std::vector<std::string> check_warnings(const engine::Diagram& d,
                                        const engine::CompiledDiagram& cd);

}  // namespace cli
