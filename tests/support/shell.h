#pragma once
/// Run a shell command from a test and keep what it printed: the CLI, sweep and report tests
/// drive the built `blocksim` this way.

#include <filesystem>
#include <string>

namespace tests {

struct ShellResult {
  int status = -1;  ///< exit status, -1 if the command did not exit normally
  std::string out;  ///< stdout and stderr together
};

/// `command` through /bin/sh with stdout and stderr sent to a pid-named temporary file, which
/// is read back and removed.
ShellResult run_shell(const std::string& command);

/// The whole content of a file ("" if it cannot be opened).
std::string read_file(const std::filesystem::path& path);

}  // namespace tests
