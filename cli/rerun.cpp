#include "cli/rerun.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "blocksim/blocksim.h"
#include "cli/json_read.h"
#include "cli/model_options.h"
#include "engine/infra/errors.h"
#include "engine/infra/file_read.h"
#include "engine/loading/parameters.h"
#include "engine/loading/xml_loader.h"
#include "engine/infra/sha256.h"

namespace cli {
namespace {

namespace fs = std::filesystem;


[[noreturn]] void refuse(const std::string& record, const std::string& message,
                         const std::string& hint) {
  engine::Diagnostic d;
  d.loc = engine::SourceLoc{record, 0, 0};
  d.message = "rerun: " + message;
  d.hint = hint;
  throw engine::DiagramError(std::move(d));
}

/// An option of `blocksim run` that takes a value (the next argument).
bool takes_value(const std::string& a) {
  const OptionSpec* row = find_option(a, "run");
  return row && !row->metavar.empty();
}

/// `args` (the recorded command, "run" first) without every `flag VALUE` pair of the flags in
/// `drop`.
std::vector<std::string> without(const std::vector<std::string>& args,
                                 const std::vector<std::string>& drop) {
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < args.size(); ++i) {
    bool dropped = false;
    for (const auto& d : drop) dropped = dropped || args[i] == d;
    if (dropped && i + 1 < args.size()) {
      ++i;
      continue;
    }
    kept.push_back(args[i]);
    if (i > 0 && takes_value(args[i]) && i + 1 < args.size()) kept.push_back(args[++i]);
  }
  return kept;
}

/// The value the recorded command gives `flag` (the last one), if any.
std::optional<std::string> value_of(const std::vector<std::string>& args,
                                    const std::vector<std::string>& flags) {
  std::optional<std::string> v;
  for (std::size_t i = 1; i + 1 < args.size(); ++i) {
    bool hit = false;
    for (const auto& f : flags) hit = hit || args[i] == f;
    if (hit) v = args[i + 1];
    if (takes_value(args[i])) ++i;
  }
  return v;
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(a, ea), cb = fs::weakly_canonical(b, eb);
  if (!ea && !eb) return ca == cb;
  return a.lexically_normal() == b.lexically_normal();
}

}  // namespace

int cmd_rerun(const Options& o, int (*run)(const Options&)) {
  // Options of run that rerun does not pass on (--set, --t-end, ...) never reach here: the
  // option table refuses them for rerun (a changed --set would be another run, not this one).
  const Json rec = parse_json_file(o.file, "run record");
  const Json* argv = rec.get("argv");
  const Json* files = rec.get("files");
  const Json* diagram = rec.get("diagram");
  if (!argv || !files || !diagram || argv->kind != Json::Kind::kArray ||
      files->kind != Json::Kind::kArray || diagram->kind != Json::Kind::kString)
    throw std::runtime_error(o.file + ": not a blocksim run record with argv, files and diagram "
                             "(written by blocksim run since version 0.1.0 with records)");
  std::vector<std::string> args;
  for (const Json& a : argv->array) {
    if (a.kind != Json::Kind::kString)
      refuse(o.file, "the record's \"argv\" holds a value that is not a string",
             "argv is the recorded command, one string per argument");
    args.push_back(a.string);
  }
  if (args.empty() || args[0] != "run")
    throw std::runtime_error(o.file + ": the recorded command is not a run");

  // Paths given to rerun itself are relative to the current directory; the record's relative
  // paths (diagram, argv) to the directory it was run from ("cwd"): the check and the run below
  // happen there, whatever the current directory.
  std::optional<std::string> out = o.out, figures = o.figures, animations = o.animations;
  if (out) out = fs::absolute(*out).lexically_normal().string();
  if (figures) figures = fs::absolute(*figures).lexically_normal().string();
  if (animations) animations = fs::absolute(*animations).lexically_normal().string();
  std::vector<std::string> more_includes;  // searched after the recorded directories
  for (const auto& d : o.include_paths)
    more_includes.push_back(fs::absolute(d).lexically_normal().string());
  const Json* cwd = rec.get("cwd");
  if (cwd && !cwd->string.empty() && fs::path(cwd->string) != fs::current_path()) {
    std::error_code ec;
    fs::current_path(cwd->string, ec);
    if (ec)
      refuse(o.file,
             "cannot change to the directory the run was made in, '" + cwd->string +
                 "': " + ec.message(),
             "the record's relative paths (diagram, --out) are relative to it");
  }

  // Every recorded file still has its hash, and the diagram is one of them.
  const fs::path top_dir = fs::path(diagram->string).parent_path();
  bool diagram_listed = false;
  for (const Json& f : files->array) {
    const Json* p = f.get("path");
    const Json* h = f.get("sha256");
    if (!p || !h) continue;
    const std::string path = (top_dir / p->string).lexically_normal().string();
    diagram_listed = diagram_listed || same_file(path, diagram->string);
    std::string now, msg;
    try {
      now = engine::sha256_hex(
          engine::read_regular_file(path, engine::kMaxDataFileBytes, "recorded file"));
      msg = path + " changed since the run (sha256 recorded " + h->string.substr(0, 12) +
            "..., now " + now.substr(0, 12) + "...)";
    } catch (const std::exception& e) {  // missing, not a regular file, too large
      msg = "cannot check " + path + " against its recorded sha256: " + e.what();
    }
    if (now == h->string) continue;
    if (!o.force) refuse(o.file, msg, "pass --force to run it anyway");
    std::cerr << "blocksim: rerun: " << msg << " (--force: running anyway)\n";
  }
  // Every recorded block plugin still has its hash (checked before the load below opens it).
  if (const Json* plugins = rec.get("plugins"); plugins && plugins->kind == Json::Kind::kArray) {
    for (const Json& p : plugins->array) {
      const Json* path = p.get("path");
      const Json* h = p.get("sha256");
      if (!path || !h || path->kind != Json::Kind::kString || h->kind != Json::Kind::kString)
        refuse(o.file, "an entry of the record's \"plugins\" lacks its \"path\" or \"sha256\"",
               "\"plugins\" lists every block plugin the run loaded, with its SHA-256");
      std::string now, msg;
      try {
        now = engine::sha256_hex(
            engine::read_regular_file(path->string, engine::kMaxPluginFileBytes, "recorded plugin"));
        msg = "block plugin " + path->string + " changed since the run (sha256 recorded " +
              h->string.substr(0, 12) + "..., now " + now.substr(0, 12) + "...)";
      } catch (const std::exception& e) {
        msg = "cannot check block plugin " + path->string + " against its recorded sha256: " +
              e.what();
      }
      if (now == h->string) continue;
      if (!o.force) refuse(o.file, msg, "pass --force to run it anyway");
      std::cerr << "blocksim: rerun: " << msg << " (--force: running anyway)\n";
    }
  }
  // The recorded operating point (run --initial OP.json) still has its hash.
  const Json* initial = rec.get("initial");
  const Json* initial_path = nullptr;
  if (initial) {
    initial_path = initial->kind == Json::Kind::kObject ? initial->get("path") : nullptr;
    const Json* h = initial->kind == Json::Kind::kObject ? initial->get("sha256") : nullptr;
    if (!initial_path || !h || initial_path->kind != Json::Kind::kString ||
        h->kind != Json::Kind::kString)
      refuse(o.file, "the record's \"initial\" lacks its \"path\" or \"sha256\"",
             "\"initial\" names the operating point the run started from (--initial), with its "
             "SHA-256");
    std::string now, msg;
    try {
      now = engine::sha256_hex(engine::read_regular_file(
          initial_path->string, engine::kMaxDataFileBytes, "recorded operating point"));
      msg = "operating point " + initial_path->string + " (--initial) changed since the run " +
            "(sha256 recorded " + h->string.substr(0, 12) + "..., now " + now.substr(0, 12) +
            "...)";
    } catch (const std::exception& e) {
      msg = "cannot check operating point " + initial_path->string +
            " (--initial) against its recorded sha256: " + e.what();
    }
    if (now != h->string) {
      if (!o.force) refuse(o.file, msg, "pass --force to run it anyway");
      std::cerr << "blocksim: rerun: " << msg << " (--force: running anyway)\n";
    }
  }
  if (!diagram_listed)
    refuse(o.file,
           "the record's \"files\" do not list its \"diagram\" '" + diagram->string +
               "': its sha256 cannot be checked",
           "\"files\" lists every file the run read, the diagram first");

  // The command again, its output folders and run name replaced by those given to rerun.
  std::vector<std::string> drop;
  if (out) drop.insert(drop.end(), {"--out", "-o"});
  const std::optional<std::string> recorded_figures = value_of(args, {"--figures"});
  if (!figures && out && recorded_figures)
    figures = (fs::path(*out) / "figures").string();  // not the recorded folder
  if (figures) drop.push_back("--figures");
  const std::optional<std::string> recorded_animations = value_of(args, {"--animations"});
  if (!animations && out && recorded_animations)
    animations = (fs::path(*out) / "animations").string();  // not the recorded folder
  if (animations) drop.push_back("--animations");
  std::string animation_formats;  // rerun --animation-format: instead of the recorded list
  for (const auto& f : o.animation_formats)
    animation_formats += (animation_formats.empty() ? "" : ",") + f;
  if (!animation_formats.empty()) drop.push_back("--animation-format");
  if (o.run_name) drop.push_back("--run-name");
  const Json* include = rec.get("include_paths");
  const bool recorded_includes = include && include->kind == Json::Kind::kArray;
  if (recorded_includes) drop.push_back("--include-path");
  args = without(args, drop);
  if (out) args.insert(args.end(), {"--out", *out});
  if (figures) args.insert(args.end(), {"--figures", *figures});
  if (animations) args.insert(args.end(), {"--animations", *animations});
  if (!animation_formats.empty()) args.insert(args.end(), {"--animation-format", animation_formats});
  if (o.run_name) args.insert(args.end(), {"--run-name", *o.run_name});
  if (recorded_includes) {
    for (const Json& d : include->array)
      if (d.kind == Json::Kind::kString) args.insert(args.end(), {"--include-path", d.string});
    // The recorded directories are the whole search (they include BLOCKSIM_PATH's at the
    // time): this environment's BLOCKSIM_PATH must not add others.
    ::unsetenv("BLOCKSIM_PATH");
  }
  for (const auto& d : more_includes) args.insert(args.end(), {"--include-path", d});
  args.insert(args.begin(), "blocksim");
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  Options again;
  try {
    again = parse(static_cast<int>(cargs.size()), cargs.data());
  } catch (const UsageError& e) {
    refuse(o.file, std::string("the recorded command is not a valid run: ") + e.what(),
           "the record's \"argv\" is the command blocksim run was given");
  }
  if (again.command != "run") throw std::runtime_error(o.file + ": the recorded command is not a run");
  // A relative diagram the run found on the search path (the installed diagrams, BLOCKSIM_PATH)
  // is found there again (engine::find_diagram_file).
  engine::LoadOptions search;
  search.include_paths = again.include_paths;
  if (!same_file(engine::find_diagram_file(again.file, search), diagram->string))
    refuse(o.file,
           "the record's \"argv\" runs '" + again.file + "' but its \"diagram\" is '" +
               diagram->string + "', the file whose sha256 is checked",
           "the record was edited or is damaged; run the diagram with blocksim run instead");
  // The operating point it starts from is the recorded one.
  if (again.initial ? !(initial_path && same_file(*again.initial, initial_path->string))
                    : initial_path != nullptr) {
    const std::string msg =
        !again.initial
            ? "the record's \"initial\" is " + initial_path->string +
                  ", but the recorded command does not start from it (no --initial)"
            : "the recorded command starts from --initial " + *again.initial + ", " +
                  (initial_path ? "but the record's \"initial\" is " + initial_path->string
                                : std::string("which the record does not list with its sha256"));
    if (!o.force)
      refuse(o.file, msg, "the record's \"argv\" and \"initial\" disagree; pass --force to run it anyway");
    std::cerr << "blocksim: rerun: " << msg << " (--force: running anyway)\n";
  }
  // The files this load reads are the recorded ones: an include the search now finds elsewhere
  // (a new file beside the including one, another include directory) is not the file checked.
  {
    const auto d = blocksim::Model::read(again.file, model_options(again));
    if (d->parameters) {
      std::vector<fs::path> recorded;
      for (const Json& f : files->array)
        if (const Json* p = f.get("path")) recorded.push_back(top_dir / p->string);
      for (const auto& f : d->parameters->files) {
        bool found = false;
        for (const auto& r : recorded) found = found || same_file(r, f.path);
        if (found) continue;
        const std::string msg = "the run would read " + f.path +
                                ", which the record does not list (it read other files)";
        if (!o.force)
          refuse(o.file, msg,
                 "an include is now found elsewhere than when the run was made; pass --force "
                 "to run it anyway");
        std::cerr << "blocksim: rerun: " << msg << " (--force: running anyway)\n";
      }
      // The same for the block plugins: each one the load uses is one the record lists.
      std::vector<std::string> recorded_plugins;
      if (const Json* ps = rec.get("plugins"); ps && ps->kind == Json::Kind::kArray)
        for (const Json& p : ps->array)
          if (const Json* path = p.get("path"); path && path->kind == Json::Kind::kString)
            recorded_plugins.push_back(path->string);
      for (const auto& p : d->parameters->plugins) {
        bool found = false;
        for (const auto& r : recorded_plugins) found = found || same_file(r, p.path);
        if (found) continue;
        const std::string msg = "the run would load block plugin " + p.path +
                                ", which the record does not list (it loaded other plugins)";
        if (!o.force)
          refuse(o.file, msg,
                 "a <plugin> file is now found elsewhere than when the run was made; pass "
                 "--force to run it anyway");
        std::cerr << "blocksim: rerun: " << msg << " (--force: running anyway)\n";
      }
    }
  }
  if (o.quiet) again.quiet = true;
  if (o.max_output_bytes) again.max_output_bytes = o.max_output_bytes;
  return run(again);
}

}  // namespace cli
