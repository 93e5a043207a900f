#pragma once
// The command-line reference in three forms, each rendered from the command and option tables
// of cli/options.h (the tables `blocksim --help` prints): docs/cli.md (Markdown), the manual
// page blocksim.1 (roff) and the bash completion script. `blocksim help --format F` prints them.

#include <string>
#include <vector>

#include "cli/options.h"

namespace cli {

/// docs/cli.md: the commands in a table, then each command's synopsis, summary, operands and
/// options.
std::string markdown_reference();
/// blocksim.1: the same, as a manual page (man -l blocksim.1).
std::string man_page();
/// The bash completion of blocksim: `source <(blocksim help --format bash)`.
std::string bash_completion();
/// The reference in the format of help_formats() named `format` ("" for an unknown one).
std::string reference(const std::string& format);

/// The values of an option that takes one of a fixed set, as its metavar ("cobot|arm") or else
/// its help lists them ("csv | mat | both (default csv)" gives csv, mat, both); empty for any
/// other option.
std::vector<std::string> option_choices(const OptionSpec& row);

/// What the completion offers for a value or an operand.
struct ValueCompletion {
  enum class Kind {
    kNothing,     ///< a free value (a number, an expression, a name)
    kWords,       ///< one of `words` (option_choices)
    kDirectories, ///< a directory (DIR)
    kFiles,       ///< any file (FILE), or a file ending in "." + `extension` (OP.json, RUN.csv)
    kBlockTypes,  ///< a block type (blocks [TYPE]), as `blocksim blocks --list` lists them
  };
  Kind kind = Kind::kNothing;
  std::vector<std::string> words;
  std::string extension;
};

/// The value of the option of this row: from its choices, else from its metavar.
ValueCompletion value_completion(const OptionSpec& row);
/// The operands of `command`: a diagram (its operand message says so) is a .xml file, the
/// others follow their name as a metavar does (RUN.json, RUN.csv..., DIR..., [TYPE]).
ValueCompletion operand_completion(const CommandSpec& command);

}  // namespace cli
