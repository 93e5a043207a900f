#pragma once
/// Result files of a run, written atomically (to a temporary "<path>.<pid>-<n>.part" unique to
/// the writing process and thread, then renamed), so a reader never sees a half-written file, a
/// failed write leaves no file behind, and two processes writing the same path at once never
/// write into the same temporary file.
///
///   DIR/<name>.csv   header row "t,<columns...>", then one row per output time, numbers only
///                    (shortest representation that reads back to the same double)
///   DIR/<name>.json  run metadata: diagram path and content hash, solver and tolerances,
///                    parameters, statistics, wall time, whether the run completed, the error,
///                    and "csv_sha256", the SHA-256 of the CSV it was written with
///
/// The two files of one run belong together. Both are written to their temporary names first;
/// then commit_parts() renames them (CSV first, JSON last) while it holds an exclusive flock on
/// their directory, so the commits of two runs of the same name never interleave: once a JSON
/// is in place, the CSV beside it is the one it describes, until another whole commit. A
/// reader that may run during a commit takes a shared flock on the directory while it opens
/// both files, or checks the JSON's "csv_sha256" against the CSV.

#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/running/simulation.h"

namespace engine {

/// Write `text` to `path` atomically. Throws std::runtime_error naming the path and errno.
void write_file_atomic(const std::string& path, const std::string& text);

/// A temporary name for `path`, unique among the processes and threads writing beside it:
/// "<path>.<pid>-<counter>.part".
std::string part_path(const std::string& path);

/// Write `text` to a new part_path(path) and return that name; nothing is renamed. Throws
/// std::runtime_error naming the path and errno, leaving no file.
std::string write_part(const std::string& path, const std::string& text);

/// Commit one run's files: rename each (part, final path) in order while holding an exclusive
/// flock on the directory of the first final path (see the top of this file). When a rename
/// fails, the parts not yet renamed are removed, and so is a regular file left at the failing
/// final path (it belongs to an earlier run, not to the files already renamed); then throws
/// std::runtime_error naming both paths.
void commit_parts(const std::vector<std::pair<std::string, std::string>>& renames);

/// SHA-256 of a file's bytes as 64 hex digits (read through a memory map: no copy of a large
/// file in memory). Throws std::runtime_error when it cannot be read.
std::string file_sha256(const std::string& path);

/// CSV text of a log (header + rows). The log must have kept its rows (Log::kept()).
std::string csv_text(const Log& log);

/// Upper bound of the bytes one CSV value takes: the longest shortest-round-trip double
/// ("-2.2250738585072014e-308", 24 characters) and its separator.
constexpr long long kCsvBytesPerValue = 25;

/// The default cap on a run's output, estimated as the CSV it writes (rows x columns x
/// kCsvBytesPerValue): 2 GiB. A run above it is refused before it starts, whatever the free disk
/// space; `blocksim run/rerun/sweep --max-output SIZE` and Python's max_output= raise it (0: no cap).
inline constexpr double kDefaultMaxOutputBytes = 2.0 * 1024 * 1024 * 1024;

/// The most bytes the CSV of `rows` rows of these columns can take (header included).
double csv_bytes_bound(const std::vector<std::string>& columns, long long rows);

/// Throws DiagramError at `where` when `max_bytes` > 0 and csv_bytes_bound(columns, rows) exceeds
/// it; the message gives the estimate, its factors, the cap and how to raise it.
void check_output_cap(const std::vector<std::string>& columns, long long rows, double max_bytes,
                      const SourceLoc& where);

/// A CSV file written row by row as the run produces them (a RowSink), so a long run's memory
/// does not grow with its length. Rows go to part_path(path) through a fixed buffer; commit()
/// flushes and renames it to `path` (also after a failed or interrupted run: the rows so far
/// are kept, the metadata says "completed": false); or finish() flushes and closes it and the
/// caller renames part() with commit_parts() and calls committed(). Destroyed before that (an
/// exception before the run ended), it removes the .part file: no half-written file is left.
class CsvStream final : public RowSink {
 public:
  /// Opens part_path(path) and writes the header. Throws DiagramError, before anything runs,
  /// when `rows` rows of these columns (at kCsvBytesPerValue a value) would exceed the free
  /// space of the file's directory (both numbers in the message; statvfs), and
  /// std::runtime_error when the file cannot be created.
  CsvStream(std::string path, const std::vector<std::string>& columns, long long rows,
            const SourceLoc& where);
  ~CsvStream() override;
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;

  void write_row(std::span<const double> row) override;  ///< throws OutputWriteError
  /// Flush, close and rename to the final path. Throws std::runtime_error naming the path.
  void commit();
  /// Flush and close the part file (not renamed). Throws std::runtime_error naming the path.
  void finish();
  /// The part file has been renamed to its final path by the caller: nothing to remove.
  void committed() { done_ = true; }
  const std::string& part() const { return part_; }
  const std::string& path() const { return path_; }
  long long rows() const { return rows_; }

 private:
  void flush();
  std::string path_, part_;
  bool done_ = false;
  std::FILE* f_ = nullptr;
  std::string buf_;
  std::size_t flush_at_ = 0;
  long long rows_ = 0;
};

/// Extra key/value pairs for the metadata (command line, overrides, ...), written as strings.
using MetadataExtras = std::vector<std::pair<std::string, std::string>>;

/// JSON metadata of a run.
/// `json_fields` are written as they are (values already JSON, e.g. engine/output/run_record.h).
std::string metadata_json(const CompiledDiagram& cd, const RunResult& result,
                          const MetadataExtras& extras = {}, const MetadataExtras& json_fields = {});

/// Shortest round-trip decimal form of a double ("0.1", "1e-10", "nan", "inf").
std::string format_double(double v);

/// JSON string literal with escapes, valid UTF-8 whatever bytes `s` holds: well-formed UTF-8
/// is kept as it is, every other byte 0xXX is written as the lone surrogate \udcXX
/// (U+DC80..U+DCFF, Python's "surrogateescape"), which report/json_read.cpp and Python's
/// os.fsencode() turn back into the byte.
std::string json_string(const std::string& s);
/// A number as JSON: format_double (reads back to the same double), null when not finite.
std::string json_number(double v);

}  // namespace engine
