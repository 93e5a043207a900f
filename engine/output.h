#pragma once
/// Result files of a run, written atomically (to "<path>.part", then renamed), so a reader
/// never sees a half-written file and a failed write leaves no file behind.
///
///   DIR/<name>.csv   header row "t,<columns...>", then one row per output time, numbers only
///                    (shortest representation that reads back to the same double)
///   DIR/<name>.json  run metadata: diagram path and content hash, solver and tolerances,
///                    parameters, statistics, wall time, whether the run completed, the error

#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "engine/compile.h"
#include "engine/simulation.h"

namespace engine {

/// Write `text` to `path` atomically. Throws std::runtime_error naming the path and errno.
void write_file_atomic(const std::string& path, const std::string& text);

/// CSV text of a log (header + rows). The log must have kept its rows (Log::kept()).
std::string csv_text(const Log& log);

/// Upper bound of the bytes one CSV value takes: the longest shortest-round-trip double
/// ("-2.2250738585072014e-308", 24 characters) and its separator.
constexpr long long kCsvBytesPerValue = 25;

/// A CSV file written row by row as the run produces them (a RowSink), so a long run's memory
/// does not grow with its length. Rows go to "<path>.part" through a fixed buffer; commit()
/// flushes and renames it to `path` (also after a failed or interrupted run: the rows so far
/// are kept, the metadata says "completed": false). Destroyed without commit() (an exception
/// before the run ended), it removes the .part file: no half-written file is left.
class CsvStream final : public RowSink {
 public:
  /// Opens "<path>.part" and writes the header. Throws DiagramError, before anything runs,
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
  long long rows() const { return rows_; }

 private:
  void flush();
  std::string path_, part_;
  std::FILE* f_ = nullptr;
  std::string buf_;
  std::size_t flush_at_ = 0;
  long long rows_ = 0;
};

/// Extra key/value pairs for the metadata (command line, overrides, ...), written as strings.
using MetadataExtras = std::vector<std::pair<std::string, std::string>>;

/// JSON metadata of a run.
/// `json_fields` are written as they are (values already JSON, e.g. engine/run_record.h).
std::string metadata_json(const CompiledDiagram& cd, const RunResult& result,
                          const MetadataExtras& extras = {}, const MetadataExtras& json_fields = {});

/// Shortest round-trip decimal form of a double ("0.1", "1e-10", "nan", "inf").
std::string format_double(double v);

/// JSON string literal with escapes, valid UTF-8 whatever bytes `s` holds: well-formed UTF-8
/// is kept as it is, every other byte 0xXX is written as the lone surrogate \udcXX
/// (U+DC80..U+DCFF, Python's "surrogateescape"), which cli/json_read.cpp and Python's
/// os.fsencode() turn back into the byte.
std::string json_string(const std::string& s);

}  // namespace engine
