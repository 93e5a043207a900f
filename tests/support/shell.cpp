#include "tests/support/shell.h"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

namespace tests {

ShellResult run_shell(const std::string& command) {
  namespace fs = std::filesystem;
  const fs::path log = fs::temp_directory_path() / ("blocksim_shell_" + std::to_string(::getpid()));
  const std::string cmd = command + " > " + log.string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ShellResult r;
  r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  r.out = read_file(log);
  fs::remove(log);
  return r;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace tests
