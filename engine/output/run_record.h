#pragma once
/// What the JSON record of a run adds so the run can be reproduced from it (`blocksim rerun`):
///
///   "blocksim_version"  project version            "source_commit"  git commit at configure time
///   "start_time"        UTC, ISO 8601              "run_name"       the files' base name
///   "argv"              the command, as an array   "overrides"      the --set values, once
///   "cwd"               the working directory the relative paths of "diagram" and "argv"
///                       are relative to (`blocksim rerun` runs from it)
///   "files"             every file read: path relative to the top file's directory, SHA-256
///   "plugins"           every block plugin loaded (--plugin, <plugin file=...>): "file" as
///                       given, "path" canonical, "sha256" (`blocksim rerun` refuses a changed
///                       one, as a changed file)
///   "initial"           only after `run --initial OP.json`: the operating point the run started
///                       from, "file" as given, "path" canonical, "sha256" (`blocksim rerun`
///                       refuses a changed one, as a changed file)
///   "include_paths"     the include directories the load searched, absolute, in order: the
///                       --include-path values, then BLOCKSIM_PATH's, then the installed
///                       diagrams (`blocksim rerun` passes them back, so a rerun needs neither)
///   "resolved"          every parameter and block attribute by path, as evaluated
///
/// Each field comes pre-rendered as JSON for metadata_json (engine/output/output.h); strings are valid
/// UTF-8 whatever bytes a path or name holds (engine::json_string).

#include <string>
#include <utility>
#include <vector>

#include "engine/model/diagram.h"

namespace engine {

/// Version of this build ("0.1.0") and the source commit it was configured from ("unknown"
/// outside a git checkout; "-dirty" when the tree had changes).
const char* blocksim_version();
const char* blocksim_source_commit();

/// The current time, UTC, ISO 8601 with seconds: "YYYY-MM-DDThh:mm:ssZ".
std::string utc_now_iso8601();

struct RecordInfo {
  std::string run_name;
  std::string start_time;
  std::vector<std::string> argv;  ///< the command without the program name
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string initial;         ///< the --initial OP.json as given; empty without it
  std::string initial_sha256;  ///< its SHA-256 (hex)
};

/// The fields above as (key, JSON text) pairs.
std::vector<std::pair<std::string, std::string>> record_fields(const Diagram& top,
                                                               const RecordInfo& info);

/// Path of a file read by the load, relative to the top file's directory.
std::string relative_to_top(const std::string& file, const std::string& top);

}  // namespace engine
