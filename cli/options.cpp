#include "cli/options.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cli {
namespace {

double parse_number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(v))
    throw UsageError(flag + " expects a number, got '" + text + "'");
  return v;
}

}  // namespace

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 0; i < argc; ++i) o.argv.emplace_back(argv[i]);
  if (argc < 2) throw UsageError("no command given");
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    o.command = "help";
    return o;
  }
  if (cmd == "--version") {
    o.command = "version";
    return o;
  }
  o.command = cmd;
  if (cmd != "run" && cmd != "check" && cmd != "blocks" && cmd != "graph" && cmd != "params" &&
      cmd != "rerun" && cmd != "draw" && cmd != "sweep" && cmd != "sweep-merge" &&
      cmd != "plot" && cmd != "report")
    throw UsageError("unknown command '" + cmd + "'");
  auto value = [&](int& i, const std::string& flag) -> std::string {
    if (i + 1 >= argc) throw UsageError(flag + " needs a value");
    return argv[++i];
  };
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" || a == "-o") {
      o.out = value(i, a);
    } else if (a == "--figures") {
      o.figures = value(i, a);
    } else if (a == "--set") {
      const std::string kv = value(i, a);
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw UsageError("--set expects NAME=VALUE, got '" + kv + "'");
      o.sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (a == "--log") {
      const std::string kv = value(i, a);
      const auto eq = kv.find('=');
      if (eq == std::string::npos)
        o.logs.emplace_back(kv, kv);
      else
        o.logs.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
      if (o.logs.back().second.find_first_of(",\"\r\n") != std::string::npos)
        throw UsageError("--log " + kv.substr(0, 200) +
                         ": a CSV column name may not contain ',', '\"', CR or LF");
    } else if (a == "--include-path") {
      const std::string dir = value(i, a);
      if (dir.empty()) throw UsageError(a + " needs a directory");
      o.include_paths.push_back(dir);
    } else if (a == "--t-end") {
      o.settings.t_end = parse_number(a, value(i, a));
    } else if (a == "--solver") {
      o.settings.solver = value(i, a);
    } else if (a == "--rtol") {
      o.settings.rtol = parse_number(a, value(i, a));
    } else if (a == "--atol") {
      o.settings.atol = parse_number(a, value(i, a));
    } else if (a == "--max-step") {
      o.settings.max_step = parse_number(a, value(i, a));
    } else if (a == "--restart") {
      o.settings.restart = value(i, a);
    } else if (a == "--linear-solver") {
      o.settings.linear_solver = value(i, a);
    } else if (a == "--step") {
      o.settings.step = parse_number(a, value(i, a));
    } else if (a == "--output-step") {
      o.settings.output_step = parse_number(a, value(i, a));
    } else if (a == "--run-name") {
      o.run_name = value(i, a);
      const std::string& n = *o.run_name;
      if (n.empty() || n == "." || n == ".." || n.find('/') != std::string::npos)
        throw UsageError("--run-name expects a file name without '/', got '" + n + "'");
    } else if (a == "--format") {
      o.format = value(i, a);
      if (o.format != "csv" && o.format != "mat" && o.format != "both")
        throw UsageError("--format expects csv, mat or both, got '" + o.format + "'");
    } else if (a == "--log-state") {
      o.log_states.push_back(value(i, a));
    } else if (a == "--force" && cmd == "rerun") {
      o.force = true;
    } else if (a == "--depth" && cmd == "draw") {
      const double d = parse_number(a, value(i, a));
      if (d < 0 || d != static_cast<int>(d))
        throw UsageError("--depth expects a whole number >= 0, got '" + std::string(argv[i]) + "'");
      o.depth = static_cast<int>(d);
    } else if (a == "--x" && cmd == "plot") {
      o.x = value(i, a);
    } else if (a == "--y" && cmd == "plot") {
      o.ys.push_back(value(i, a));
    } else if (a == "--label" && cmd == "plot") {
      o.labels.push_back(value(i, a));
    } else if (a == "--title" && cmd == "plot") {
      o.title = value(i, a);
    } else if ((a == "--xlabel" || a == "--ylabel") && cmd == "plot") {
      (a == "--xlabel" ? o.xlabel : o.ylabel) = value(i, a);
    } else if (cmd == "plot" && !a.empty() && a[0] != '-') {
      o.files.push_back(a);
    } else if (a == "--vary" && cmd == "sweep") {
      o.varies.push_back(value(i, a));
    } else if (a == "--metric" && cmd == "sweep") {
      o.metrics.push_back(value(i, a));
    } else if (a == "--zip" && cmd == "sweep") {
      o.zip = true;
    } else if (a == "--jobs" && cmd == "sweep") {
      const double j = parse_number(a, value(i, a));
      if (j < 0 || j != static_cast<int>(j) || j > 4096)
        throw UsageError("--jobs expects a whole number 0..4096 (0: one per hardware thread), "
                         "got '" + std::string(argv[i]) + "'");
      o.jobs = static_cast<int>(j);
    } else if (a == "--shard" && cmd == "sweep") {
      const std::string kn = value(i, a);
      const auto slash = kn.find('/');
      int k = 0, n = 0;
      char extra = 0;
      if (slash == std::string::npos ||
          std::sscanf(kn.c_str(), "%d/%d%c", &k, &n, &extra) != 2 || n < 1 || k < 1 || k > n)
        throw UsageError("--shard expects K/N with 1 <= K <= N (e.g. 3/8), got '" + kn + "'");
      o.shard = std::make_pair(k, n);
    } else if (cmd == "sweep-merge" && !a.empty() && a[0] != '-') {
      o.files.push_back(a);
    } else if (a == "--facts" && cmd == "report") {
      o.facts.push_back(value(i, a));
    } else if (a == "--jobs" && cmd == "report") {
      const double n = parse_number(a, value(i, a));
      if (n < 1 || n > 64 || n != static_cast<int>(n))
        throw UsageError("--jobs expects a whole number in 1..64, got '" + std::string(argv[i]) + "'");
      o.report_jobs = static_cast<int>(n);
    } else if (a == "--list" && cmd == "blocks") {
      o.list = true;
    } else if (a == "--quiet" || a == "-q") {
      o.quiet = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (o.file.empty()) {
      o.file = a;
    } else {
      throw UsageError("unexpected argument '" + a + "'");
    }
  }
  if (cmd == "plot") {
    if (o.files.empty()) throw UsageError("plot needs one or more RUN.csv files");
    if (o.ys.empty()) throw UsageError("plot needs at least one --y COLUMN");
    if (!o.out) throw UsageError("plot needs -o FILE.png (or .svg)");
    return o;
  }
  if (cmd == "sweep-merge") {
    if (o.files.empty()) throw UsageError("sweep-merge needs one or more sweep DIRs");
    return o;
  }
  if (cmd == "report") {
    if (!o.file.empty()) throw UsageError("report takes no FILE (use --facts FILE)");
    return o;
  }
  if (o.file.empty() && cmd != "blocks") throw UsageError(cmd + " needs a diagram FILE");
  if (cmd == "sweep") {
    if (o.varies.empty()) throw UsageError("sweep needs at least one --vary PATH=VALUES");
    if (!o.out) throw UsageError("sweep needs --out DIR");
    if (!o.include_paths.empty()) throw UsageError("--include-path is not supported by sweep yet");
    if (o.figures) throw UsageError("--figures is an option of run; sweep writes no figures");
    if (o.run_name) throw UsageError("--run-name is an option of run and rerun; sweep names each run from its values");
    return o;
  }
  if (cmd == "blocks" && !o.include_paths.empty())
    throw UsageError("--include-path is an option of run, check, graph and draw");
  if (cmd != "run" && cmd != "graph" && cmd != "rerun" && cmd != "draw" && o.out)
    throw UsageError("--out is an option of run, rerun, graph and draw");
  return o;
}

}  // namespace cli
