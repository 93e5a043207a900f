#pragma once
// Command-line options of `blocksim` and the hooks through which domain features (figures,
// check warnings) join the run and check commands.

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/compile.h"
#include "engine/diagram.h"
#include "engine/simulation.h"

namespace cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string command;  ///< run | check | blocks | graph | draw | help | version
  std::string file;     ///< diagram file (or block type for `blocks`)
  std::optional<std::string> out;
  std::optional<std::string> figures;  ///< --figures DIR
  std::vector<std::pair<std::string, std::string>> sets;
  std::vector<std::pair<std::string, std::string>> logs;  ///< address, name
  std::vector<std::string> include_paths;  ///< --include-path DIR (repeatable)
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
  std::optional<std::string> xlabel, ylabel;  ///< plot --xlabel TEXT, --ylabel TEXT
  std::vector<std::string> varies;   ///< sweep --vary PATH=VALUES (repeatable)
  std::vector<std::string> metrics;  ///< sweep --metric NAME=EXPR (repeatable)
  bool zip = false;                  ///< sweep --zip
  int jobs = 1;                      ///< sweep --jobs N (0: hardware threads)
  std::optional<std::pair<int, int>> shard;  ///< sweep --shard K/N (1-based K)
  std::vector<std::string> facts;   ///< report --facts FILE (repeatable)
  std::optional<int> report_jobs;   ///< report --jobs N: experiments run at a time
  std::vector<std::string> argv;
};

/// Parse argv; throws UsageError with a precise message.
Options parse(int argc, char** argv);

/// Element tags the loader keeps for the CLI's own use (e.g. "figure").
std::set<std::string> extra_tags();

/// The run's name: the base name of its result files (`base` is DIR/<run name>, the file stem
/// or the name given with --run-name).
std::string run_name_of(const std::string& base);

/// Where a run's figures go: <--figures DIR>/<run name>/, so no run overwrites another's.
std::string figure_dir(const Options& o, const std::string& base);

/// After compile, before the run: validate what the run will need (figure columns).
void before_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram& cd);

/// After a run (complete or not) and after the CSV/JSON are written: render figures etc.
void after_run(const Options& o, const engine::Diagram& d, const engine::CompiledDiagram& cd,
               const engine::RunResult& r, const std::string& base);

/// Extra warnings for `blocksim check`.
std::vector<std::string> check_warnings(const engine::Diagram& d,
                                        const engine::CompiledDiagram& cd);

}  // namespace cli
