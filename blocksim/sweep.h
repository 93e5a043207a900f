#pragma once
/// Parameter sweeps over one compiled model: the grid of points, each point's run name, running
/// one point (or many, on threads that share the compiled model) with its metrics, and the
/// manifest that lists every run. `blocksim sweep` (cli/) and the Python `blocksim.sweep` both
/// call this.
///
///   blocksim::Sweep s;
///   s.file = "diagrams/cobot/exp_7_3_line.xml";
///   s.axes = {blocksim::parse_axis("loop.G3=2,5,10"), blocksim::parse_axis("U=0.05:0.05:0.2")};
///   s.metrics = {blocksim::parse_named_metric("e_final=final(l1-l1_ref)")};
///   s.settings.t_end = 2.0;
///   const blocksim::Grid grid(s.axes, s.zip);                 // 12 points
///   const auto base = blocksim::Model::load(s.file);          // compiled once
///   blocksim::PointResult r = blocksim::run_point(base, s, grid, 0);
///
/// Grid order: the cartesian product of the axes in the order given, the last axis varying
/// fastest (as nested loops over the axes in order); with zip, point k takes the k-th value of
/// every axis (the axes must have the same length). Point indices are 0-based in that order.
///
/// Thread-safety: Axis, Grid, Sweep and NamedMetric are immutable values once built; every
/// function here is reentrant. run_point() only reads `base` (it copies the Model, whose
/// compiled diagram is shared, const, and sets the point's values on the copy), so any number
/// of threads may call it at once with the same base model; run_points() does exactly that.
/// Errors before any run (bad --vary text, zip length mismatch, bad metric) throw SweepError.

#include <atomic>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "blocksim/blocksim.h"
#include "engine/output/metrics.h"

namespace blocksim {

/// A sweep specification error, found before any run: the message quotes what was written and
/// says what was expected ("--vary loop.G3=2:0:5: the step must not be 0").
class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Default base name of a run's files (the rule of `blocksim run` without --run-name): the file
/// stem, then each (path, value) as `__path=value`, every character other than [A-Za-z0-9._=+-]
/// replaced by '_'; a tail longer than 120 characters is cut to 100 and ends in "__" and 12
/// hex digits of its SHA-256.
std::string default_run_name(const std::string& file,
                             const std::vector<std::pair<std::string, std::string>>& sets);

/// One varied parameter: its dotted path and its values, as text (an expression each).
struct Axis {
  std::string path;
  std::vector<std::string> values;
  std::string spec;  ///< as written: "loop.G3=2,5,10"
};

/// Parse `PATH=v1,v2,...` (values kept as written, blanks trimmed; commas inside [...] or (...)
/// do not split) or `PATH=a:step:b` (a, a+step, ... up to b inclusive with a tolerance of
/// |step|*1e-9; step may be negative when b < a; each value is a + k*step rounded to 15
/// significant digits, written in the shortest form that reads back, so 0.05:0.05:0.2 gives
/// 0.05, 0.1, 0.15, 0.2). Throws SweepError (empty path or value, step 0 or of the wrong sign,
/// a range endpoint that is not a number, more than kMaxAxisValues values).
Axis parse_axis(std::string_view spec);
inline constexpr long kMaxAxisValues = 1000000;

/// A metric with the column name it gets in the manifest: `NAME=EXPR`.
struct NamedMetric {
  std::string name;
  engine::Metric metric;
};
/// Parse `NAME=EXPR` (NAME: [A-Za-z_][A-Za-z0-9_.]*); throws SweepError for a bad name and
/// engine::MetricError (wrapped in SweepError, message kept) for a bad expression.
NamedMetric parse_named_metric(std::string_view spec);

/// The points of a sweep, in a defined order (see the top of this file).
class Grid {
 public:
  /// Throws SweepError: no axis, the same path twice, zip over axes of different lengths (the
  /// lengths are named), more than kMaxPoints points.
  Grid(std::vector<Axis> axes, bool zip);
  static constexpr long kMaxPoints = 100000000;

  long size() const { return size_; }
  const std::vector<Axis>& axes() const { return axes_; }
  bool zip() const { return zip_; }
  /// The (path, value) pairs of point `index` (0 <= index < size()), in axis order.
  std::vector<std::pair<std::string, std::string>> point(long index) const;
  /// The varied paths, in axis order (the manifest's parameter columns).
  std::vector<std::string> paths() const;
  /// True when point `index`'s run name without a suffix could be another point's: one of its
  /// values shares its run-name text with another value of its axis (they differ only in
  /// characters the name replaces by '_'), or, on an axis before the last, its text holds the
  /// separator "__<path>=" of a later axis, or, on the last axis, ends in "__" and digits.
  bool name_collides(long index) const;

 private:
  std::vector<std::size_t> value_indices(long index) const;

  std::vector<Axis> axes_;
  bool zip_ = false;
  long size_ = 0;
  std::vector<std::vector<char>> collides_;  ///< per axis, per value
};

/// Everything that defines a sweep besides its grid.
struct Sweep {
  std::string file;                                         ///< the diagram
  std::vector<Axis> axes;
  bool zip = false;
  std::vector<std::pair<std::string, std::string>> sets;    ///< fixed overrides (--set)
  engine::SimSettings settings;                             ///< run overrides (--t-end, ...)
  std::vector<NamedMetric> metrics;
  /// A point whose log, written as CSV, may exceed this many bytes is an error row, refused
  /// before it runs (engine::check_output_cap; 0: no cap): `--max-output`.
  double max_output_bytes = engine::kDefaultMaxOutputBytes;
};

/// The base model of a sweep: load and compile `sweep.file` once, set the fixed overrides, and
/// check before any run that every varied path names a parameter or block attribute (unknown
/// path: SweepError with the closest paths) and that every metric reads logged columns.
/// Throws engine::DiagramError for the diagram, SweepError for the sweep.
Model prepare_base(const Sweep& sweep, Options options = {});

/// Run name of point `index`: default_run_name(file, the point's (path, value) pairs). Fixed
/// --set values are not part of the name (they are the same for every run; the JSON records
/// them; `blocksim sweep` refuses an --out that holds another sweep's manifest). Where the name
/// could be another point's (Grid::name_collides: values that differ only in characters
/// replaced by '_', or that hold the "__<path>=" separator), "__<index>" is appended. The names
/// of the points of one grid are all different.
std::string point_run_name(const Sweep& sweep, const Grid& grid, long index);

/// Check the metrics against the columns the base model logs (unknown column with a
/// suggestion); throws SweepError. Call it before running any point.
void check_metrics(const Sweep& sweep, const Model& base);

enum class PointStatus {
  kCompleted,  ///< ran to t_end
  kFailed,     ///< the simulation failed (solver, non-finite signal): partial log, located message
  kError,      ///< the point could not run (a value rejected by set(), the run settings, the
               ///< output cap) or its files could not be written
};
/// "completed", "failed", "error".
const char* status_name(PointStatus s);

/// One row of the manifest.
struct PointResult {
  long index = 0;
  std::string name;                                          ///< run name
  std::vector<std::pair<std::string, std::string>> params;   ///< the varied (path, value)
  PointStatus status = PointStatus::kError;
  bool interrupted = false;  ///< stopped by the stop flag (not a finished run)
  std::string message;       ///< the located error ("" when completed and every metric evaluated)
  double wall_s = 0.0;       ///< set() + run + metrics, seconds
  std::vector<double> metrics;  ///< one per Sweep::metrics; NaN where it could not be evaluated
  /// The run itself (log kept in memory), absent for kError: for writing the run's files.
  std::optional<engine::RunResult> run;
  /// The model with the point's values set (for the run record), absent for kError.
  std::optional<Model> model;
};

/// Run point `index`: copy `base` (the fixed overrides already set, as prepare_base leaves it),
/// set the point's values, run with
/// the sweep's settings (stopping early when `stop` becomes true), evaluate every metric over
/// the kept log (a failed run's metrics are evaluated over its partial log; one that cannot be
/// evaluated is NaN and its message is appended). Never throws for a user error: a rejected
/// value is a kError row with the located message. Thread-safe (see the top of the file).
PointResult run_point(const Model& base, const Sweep& sweep, const Grid& grid, long index,
                      const std::atomic<bool>* stop = nullptr);

/// The threads run_points() uses for `requested` jobs over `points` points: one per hardware
/// thread for 0, never more than the hardware threads (each point is a CPU-bound run holding
/// its log in memory: more threads than cores finish no sooner), nor than the points, nor
/// fewer than 1.
int effective_jobs(int requested, std::size_t points);
/// std::thread::hardware_concurrency(), at least 1.
int hardware_threads();

/// Run `indices` on effective_jobs(jobs, indices.size()) threads, all sharing `base`. `done` is called once per finished point, from the worker thread that ran it, possibly
/// concurrently with other calls (it must be thread-safe); points are taken in the order of
/// `indices`. When `stop` becomes true no new point starts and running ones stop early (their
/// results come with interrupted = true). Returns when every started point is done; an
/// exception thrown by `done` stops the sweep and is rethrown here; a thread the system cannot
/// start stops it too (no new point starts, started ones finish) and throws SweepError.
void run_points(const Model& base, const Sweep& sweep, const Grid& grid,
                const std::vector<long>& indices, int jobs,
                const std::function<void(PointResult&&)>& done,
                const std::atomic<bool>* stop = nullptr);

/// Write a run's DIR/<name>.csv (unless `write_csv` is false) and DIR/<name>.json (the same
/// record `blocksim run` writes, with `argv` the command without the program name and the
/// model's overrides, fixed and varied, and the CSV's SHA-256), committed together as
/// `blocksim run` commits them (engine::commit_parts). Needs r.run and r.model. Throws
/// std::runtime_error when a file cannot be written, leaving no file of this run behind.
void write_point_files(const std::string& dir, const Sweep& sweep, const PointResult& r,
                       const std::vector<std::string>& argv, const std::string& start_time,
                       bool write_csv = true);

/// The manifest: header `index,run,<one column per varied path>,status,wall_s,<one column per
/// metric>,message`, then one row per result sorted by index. Numbers in shortest round-trip
/// form; a field with ',', '"' or a line break is quoted (RFC 4180).
std::string manifest_header(const Sweep& sweep);
std::string manifest_row(const Sweep& sweep, const PointResult& r);
std::string manifest_csv(const Sweep& sweep, std::vector<const PointResult*> rows);

/// What identifies a sweep for sweep-merge: SHA-256 over the diagram's content hash (every file
/// it reads) and the top file's SHA-256, the vary specs, zip, the fixed sets, the run settings
/// and the metrics. Shards of one sweep have the same fingerprint.
std::string fingerprint(const Sweep& sweep, const Model& base);

/// One CSV field, quoted when needed (RFC 4180).
std::string csv_field(const std::string& s);

}  // namespace blocksim
