#pragma once
/// The bad-input corpus: one `.case` file describes one blocksim run and what it must produce
/// (format: tests/bad/README.md). Parsing, generators and the checks of a finished run live
/// here; run_bad.cpp spawns the process.

#include <csignal>
#include <string>
#include <utility>
#include <vector>

namespace badcorpus {

/// Limits every case obeys, whatever it says: every message <= 30 lines, 16 KiB.
inline constexpr int kMaxStderrLines = 30;
inline constexpr std::size_t kMaxStderrBytes = 16 * 1024;
inline constexpr double kDefaultTimeout = 20.0;

struct Case {
  std::string file;   ///< the .case file (absolute)
  std::string dir;    ///< its directory (absolute): working directory and {dir}
  std::string args;   ///< raw `args:` value (split on spaces after substitution)
  int exit = -1;      ///< expected exit status (required)
  std::vector<std::string> match, nomatch;  ///< ECMAScript regexes searched in stderr
  std::vector<std::string> out_match, out_nomatch;  ///< `stdout:`, `nostdout:`: in stdout
  std::string gen_name;                     ///< generator, empty if none
  std::vector<long long> gen_args;
  std::vector<std::string> env;             ///< NAME=VALUE (raw)
  double timeout = kDefaultTimeout;         ///< s
  double interrupt = 0.0;                   ///< s after start to send `signal` (0: never)
  int signal = SIGINT;                      ///< what `interrupt:` sends (`signal:`)
  std::vector<std::string> before;          ///< raw `before:` blocksim args, run first, in order
  std::vector<std::string> mkdirs;          ///< raw `mkdir:` paths, created before any run
  int concurrent = 1;                       ///< `concurrent: N`: N copies of args run at once
  std::vector<std::string> files, nofiles;  ///< raw paths / globs
  std::vector<std::string> before_env;      ///< NAME=VALUE (raw) for the before steps only
  /// `filematch:` / `nofilematch:` (path or glob, regex): the file's text must / must not match.
  std::vector<std::pair<std::string, std::string>> filematch, nofilematch;
  std::vector<std::string> json;            ///< raw paths / globs of files that must be JSON
  std::vector<std::string> extra_args;      ///< `arg:` values, escapes decoded (raw otherwise)
  /// `rlimit: NAME=VALUE`: the soft limit RLIMIT_NAME (and the hard one where it is lower) set
  /// to VALUE in the child before execve; NAME one of STACK, AS, NOFILE, FSIZE, CPU.
  std::vector<std::pair<int, unsigned long long>> rlimits;
  /// `mat_plugin: truncate N` / `mat_plugin: fifo`: run a link of the binary from DIR/host/,
  /// beside a blocksim_mat.so that is the first N bytes of the real one (beside the binary) or
  /// a FIFO. Empty: not used.
  std::string mat_plugin;       ///< "", "truncate" or "fifo"
  long long mat_plugin_bytes = 0;
};

/// The plugin file name `mat_plugin:` replaces (the build's blocksim_mat module).
inline constexpr const char* kMatPluginName = "blocksim_mat.so";

/// Parse a case; throws std::runtime_error "FILE:LINE: ..." on an unknown key, a missing
/// `exit:`, a bad number or an invalid regex.
Case parse_case(const std::string& text, const std::string& file);

/// Replace {out}, {gen} and {dir} in `s`.
std::string substitute(const std::string& s, const std::string& out, const std::string& gen,
                       const std::string& dir);

/// Split on runs of spaces/tabs (no quoting: a case that needs a space uses `arg:`).
std::vector<std::string> split_args(const std::string& s);

/// The argument of an `arg:` line: `value` whole, with \n, \t, \\ and \xHH decoded. Throws
/// std::runtime_error for another escape or a '\' at the end.
std::string decode_arg(const std::string& value);

/// Write the generator's input to `path` (and, for nest_files, its siblings). Throws
/// std::runtime_error for an unknown generator or wrong argument count.
void generate(const std::string& name, const std::vector<long long>& args, const std::string& path);

/// Names of the known generators (for messages).
std::vector<std::string> generator_names();

/// How the process ended.
struct Outcome {
  bool timed_out = false;
  int exit_status = -1;  ///< when it exited normally
  int signal = 0;        ///< when killed by a signal (also set on timeout: SIGKILL)
  std::string stdout_text, stderr_text;
};

/// Every way the run disagrees with the case (empty: the case passes). `out` is the expanded
/// {out} directory, `gen` the expanded {gen} path.
std::vector<std::string> check(const Case& c, const Outcome& o, const std::string& out,
                               const std::string& gen);

/// "" when `text` is one JSON value (RFC 8259 grammar) in well-formed UTF-8, else what is
/// wrong and at which byte offset.
std::string json_problem(const std::string& text);

/// Lines of `s` as a reader counts them (a last line without '\n' counts).
int count_lines(const std::string& s);

}  // namespace badcorpus
