#pragma once
/// Output rows: the Log a run returns, the RowSink it streams rows to, and the RowWriter that
/// takes each row from the workspace's buffers to both.

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/model/eval.h"

namespace engine {

/// A sink's write failure (see RowSink).
class OutputWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Receives each output row (t first, then the logged columns) as the run produces it, e.g.
/// a CSV file streamed to disk (engine/output/output.h). Must not throw from the stepping loop except
/// for a real write failure (throw OutputWriteError: the run ends with completed = false and
/// that message, blaming no block).
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void write_row(std::span<const double> row) = 0;
};

/// Logged samples: column 0 is t, one row per output time.
///
/// By default a Simulation keeps every row in `data` (the library API: tests, examples,
/// analysis). A run that streams its rows to a RowSink may drop them from memory
/// (Simulation::set_keep_log(false), what `blocksim run` does): then `data` stays empty,
/// `rows_not_kept` counts the rows that went only to the sink, and rows() still counts all.
class Log {
 public:
  std::vector<std::string> columns;
  std::vector<double> data;        ///< row-major, the rows kept in memory
  long long rows_not_kept = 0;     ///< rows streamed to a sink and not kept in `data`
  long long rows() const {
    return (columns.empty() ? 0 : static_cast<long long>(data.size() / columns.size())) +
           rows_not_kept;
  }
  bool kept() const { return rows_not_kept == 0; }
  int cols() const { return static_cast<int>(columns.size()); }
  double at(long long row, int col) const {
    return data[static_cast<std::size_t>(row) * columns.size() + col];
  }
  /// Column index by name, -1 if absent.
  int find(const std::string& name) const;
  /// A whole column; throws std::out_of_range naming the known columns if absent.
  Eigen::VectorXd column(const std::string& name) const;
};

/// The output columns of `cd`: t, then every logged signal's columns.
std::vector<std::string> log_columns(const CompiledDiagram& cd);

/// Writes a run's output rows: each row from the buffers of a RunState into the kept Log and
/// to the sink. prepare() allocates the row once; write() does not allocate.
class RowWriter {
 public:
  Log log;
  RowSink* sink = nullptr;  ///< not owned
  bool keep_log = true;

  /// A new log with the columns of `cd`. With `for_run`, ready to write `rows` rows: kept rows
  /// are reserved, after checking that they fit in this machine's memory (DiagramError at
  /// `loc`, or the diagram's file when unknown). Without, write() is not to be called (a
  /// standalone derivative evaluation logs nothing).
  void prepare(const CompiledDiagram& cd, const SourceLoc& loc, bool for_run, long long rows);
  /// Prepared for a run.
  bool logging() const { return logging_; }
  /// The row at time t (t first, then the logged columns); counts it in `rows_written`
  /// before the sink sees it.
  void write(double t, const RunState& rs, long& rows_written);

 private:
  std::size_t log_width_ = 0;
  std::vector<double> row_;  ///< the row being written (allocated once)
  /// Where each logged column after t comes from: buffer (0 signals, 1 x, 2 xd) and offset.
  std::vector<std::pair<int, int>> log_src_;
  bool logging_ = false;
};

}  // namespace engine
