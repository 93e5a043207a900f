#include "engine/running/row_writer.h"

#include <limits>

#include <unistd.h>

namespace engine {

int Log::find(const std::string& name) const {
  for (int i = 0; i < cols(); ++i)
    if (columns[i] == name) return i;
  return -1;
}

Eigen::VectorXd Log::column(const std::string& name) const {
  const int c = find(name);
  if (c < 0) {
    std::string known;
    for (const auto& n : columns) known += (known.empty() ? "" : ", ") + n;
    throw std::out_of_range("no logged column '" + name + "' (columns: " + known + ")");
  }
  Eigen::VectorXd v(rows());
  for (int r = 0; r < rows(); ++r) v[r] = at(r, c);
  return v;
}

std::vector<std::string> log_columns(const CompiledDiagram& cd) {
  std::vector<std::string> c{"t"};
  for (const LoggedSignal& ls : cd.logs) c.insert(c.end(), ls.columns.begin(), ls.columns.end());
  return c;
}

namespace {

/// Refuse, before the run, a kept log that could not fit in this machine's memory (instead
/// of a bare std::bad_alloc from the reservation, or later).
void check_log_memory(const CompiledDiagram& cd, const SourceLoc& loc, long long rows,
                      std::size_t width) {
  const long long page = sysconf(_SC_PAGESIZE), pages = sysconf(_SC_PHYS_PAGES);
  const double memory = page > 0 && pages > 0 ? static_cast<double>(page) * pages : 0.0;
  const double bytes = static_cast<double>(rows) * static_cast<double>(width) * sizeof(double);
  if ((memory > 0.0 && bytes > memory) ||
      bytes > static_cast<double>(std::numeric_limits<std::ptrdiff_t>::max() / 2)) {
    Diagnostic dg;
    dg.loc = loc;
    if (!dg.loc.known()) dg.loc.file = cd.file.empty() ? cd.name : cd.file;
    dg.message = "the in-memory log of this run would take " + format_double(bytes) +
                 " bytes (" + std::to_string(rows) + " rows x " + std::to_string(width) +
                 " columns x 8 bytes), more than this machine's " + format_double(memory) +
                 " bytes of memory";
    dg.hint =
        "raise output_step or shorten t_end; `blocksim run` streams rows to disk instead";
    throw DiagramError(dg);
  }
}

}  // namespace

void RowWriter::prepare(const CompiledDiagram& cd, const SourceLoc& loc, bool for_run,
                        long long rows) {
  log = Log{};
  log.columns = log_columns(cd);
  log_width_ = log.columns.size();
  row_.assign(log_width_, 0.0);
  log_src_.clear();
  for (const LoggedSignal& ls : cd.logs)
    for (int j = 0; j < ls.shape.size(); ++j)
      log_src_.emplace_back(ls.buffer == LoggedSignal::Buffer::kSignals  ? 0
                            : ls.buffer == LoggedSignal::Buffer::kStates ? 1
                                                                         : 2,
                            ls.offset + j);
  logging_ = for_run;
  if (for_run && keep_log) {
    check_log_memory(cd, loc, rows, log_width_);
    log.data.reserve(static_cast<std::size_t>(rows) * log_width_);
  }
}

void RowWriter::write(double t, const RunState& rs, long& rows_written) {
  const double* const from[3] = {rs.signals, rs.x, rs.xd};
  double* r = row_.data();
  *r++ = t;
  for (const auto& [buffer, offset] : log_src_) *r++ = from[buffer][offset];
  if (keep_log) {
    ENGINE_DEMAND(log.data.size() + log_width_ <= log.data.capacity());
    log.data.insert(log.data.end(), row_.begin(), row_.end());
  } else {
    ++log.rows_not_kept;
  }
  ++rows_written;
  if (sink) sink->write_row(row_);
}

}  // namespace engine
