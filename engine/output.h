#pragma once
/// Result files of a run, written atomically (to "<path>.part", then renamed), so a reader
/// never sees a half-written file and a failed write leaves no file behind.
///
///   DIR/<name>.csv   header row "t,<columns...>", then one row per output time, numbers only
///                    (shortest representation that reads back to the same double)
///   DIR/<name>.json  run metadata: diagram path and content hash, solver and tolerances,
///                    parameters, statistics, wall time, whether the run completed, the error

#include <map>
#include <string>
#include <vector>

#include "engine/compile.h"
#include "engine/simulation.h"

namespace engine {

/// Write `text` to `path` atomically. Throws std::runtime_error naming the path and errno.
void write_file_atomic(const std::string& path, const std::string& text);

/// CSV text of a log (header + rows).
std::string csv_text(const Log& log);

/// Extra key/value pairs for the metadata (command line, overrides, ...), written as strings.
using MetadataExtras = std::vector<std::pair<std::string, std::string>>;

/// JSON metadata of a run.
/// `json_fields` are written as they are (values already JSON, e.g. engine/run_record.h).
std::string metadata_json(const CompiledDiagram& cd, const RunResult& result,
                          const MetadataExtras& extras = {}, const MetadataExtras& json_fields = {});

/// Shortest round-trip decimal form of a double ("0.1", "1e-10", "nan", "inf").
std::string format_double(double v);

/// JSON string literal with escapes.
std::string json_string(const std::string& s);

}  // namespace engine
