#include "engine/output/output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/infra/sha256.h"

namespace engine {

std::string part_path(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + "." + std::to_string(static_cast<long>(::getpid())) + "-" +
         std::to_string(counter.fetch_add(1)) + ".part";
}

std::string write_part(const std::string& path, const std::string& text) {
  const std::string part = part_path(path);
  {
    std::ofstream f(part, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write '" + part + "': " + std::strerror(errno));
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) {
      std::remove(part.c_str());
      throw std::runtime_error("cannot write '" + part + "': " + std::strerror(errno));
    }
  }
  return part;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string part = write_part(path, text);
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(part.c_str());
    throw std::runtime_error("cannot rename '" + part + "' to '" + path + "': " + why);
  }
}

namespace {

std::string dir_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
}

// An exclusive flock on a directory, released when destroyed. Best effort: where the file
// system has no flock (some network file systems), the commit goes on without it.
class DirLock {
 public:
  explicit DirLock(const std::string& dir) : fd_(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) return;
    int rc;
    do rc = ::flock(fd_, LOCK_EX);
    while (rc != 0 && errno == EINTR);
  }
  ~DirLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_;
};

}  // namespace

void commit_parts(const std::vector<std::pair<std::string, std::string>>& renames) {
  if (renames.empty()) return;
  const DirLock lock(dir_of(renames.front().second));
  for (std::size_t i = 0; i < renames.size(); ++i) {
    const auto& [part, path] = renames[i];
    if (std::rename(part.c_str(), path.c_str()) == 0) continue;
    const std::string why = std::strerror(errno);
    for (std::size_t j = i; j < renames.size(); ++j) std::remove(renames[j].first.c_str());
    struct stat st {};
    if (i > 0 && ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) std::remove(path.c_str());
    throw std::runtime_error("cannot rename '" + part + "' to '" + path + "': " + why);
  }
}

std::string file_sha256(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw std::runtime_error("cannot read '" + path + "': " + why);
  }
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  if (size == 0) {
    ::close(fd);
    return sha256_hex("");
  }
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  const int map_errno = errno;
  ::close(fd);
  if (p == MAP_FAILED)
    throw std::runtime_error("cannot read '" + path + "': " + std::strerror(map_errno));
  ::madvise(p, size, MADV_SEQUENTIAL);
  std::string h = sha256_hex(std::string_view(static_cast<const char*>(p), size));
  ::munmap(p, size);
  return h;
}

double csv_bytes_bound(const std::vector<std::string>& columns, long long rows) {
  std::size_t header = 1;
  for (const auto& c : columns) header += c.size() + 1;
  return static_cast<double>(header) + static_cast<double>(rows) *
                                           static_cast<double>(columns.size()) *
                                           static_cast<double>(kCsvBytesPerValue);
}

void check_output_cap(const std::vector<std::string>& columns, long long rows, double max_bytes,
                      const SourceLoc& where) {
  const double need = csv_bytes_bound(columns, rows);
  if (!(max_bytes > 0) || need <= max_bytes) return;
  Diagnostic dg;
  dg.loc = where;
  dg.message = "the CSV of this run may take up to " + format_double(need) + " bytes (" +
               std::to_string(rows) + " rows x " + std::to_string(columns.size()) + " columns x " +
               std::to_string(kCsvBytesPerValue) + " bytes), more than the output cap of " +
               format_double(max_bytes) + " bytes";
  dg.hint = "raise the cap with --max-output SIZE (blocksim run, rerun, sweep; K, M, G, T "
            "suffixes; 0: no cap) or max_output= (Python), or raise output_step, shorten t_end "
            "or log fewer signals";
  throw DiagramError(dg);
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

namespace {

void append_header(std::string& s, const std::vector<std::string>& columns) {
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) s += ',';
    s += columns[c];
  }
  s += '\n';
}

/// One CSV row; never allocates when `s` has kCsvBytesPerValue * row.size() spare capacity.
/// The row is formatted into a stack buffer (std::to_chars, shortest round-trip form) and
/// appended in one piece per 32 values.
void append_row(std::string& s, std::span<const double> row) {
  constexpr std::size_t kValue = static_cast<std::size_t>(kCsvBytesPerValue);
  constexpr std::size_t kChunk = 32 * kValue + 1;
  char buf[kChunk];
  char* p = buf;
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (static_cast<std::size_t>(buf + kChunk - p) < kValue + 1) {
      s.append(buf, p);
      p = buf;
    }
    if (c) *p++ = ',';
    const double v = row[c];
    if (std::isfinite(v)) {
      p = std::to_chars(p, buf + kChunk, v).ptr;
    } else {
      const char* w = std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
      const std::size_t len = std::strlen(w);
      std::memcpy(p, w, len);
      p += len;
    }
  }
  *p++ = '\n';
  s.append(buf, p);
}

}  // namespace

std::string csv_text(const Log& log) {
  ENGINE_DEMAND(log.kept());
  std::string s;
  std::size_t header = 1;
  for (const auto& c : log.columns) header += c.size() + 1;
  // Values print as up to 24 characters (typically ~18) plus a separator: reserving the bound
  // means the string never grows while it is written.
  s.reserve(header + static_cast<std::size_t>(log.rows()) *
                         static_cast<std::size_t>(log.cols()) * kCsvBytesPerValue);
  append_header(s, log.columns);
  const std::size_t w = log.columns.size();
  for (long long r = 0; r < log.rows(); ++r)
    append_row(s, std::span<const double>(log.data.data() + static_cast<std::size_t>(r) * w, w));
  return s;
}

CsvStream::CsvStream(std::string path, const std::vector<std::string>& columns, long long rows,
                     const SourceLoc& where)
    : path_(std::move(path)), part_(part_path(path_)) {
  const std::string dir = dir_of(path_);
  std::size_t header = 1;
  for (const auto& c : columns) header += c.size() + 1;
  const double need = csv_bytes_bound(columns, rows);
  struct statvfs fs {};
  if (statvfs(dir.c_str(), &fs) == 0) {
    const double free_bytes = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
    if (need > free_bytes) {
      Diagnostic dg;
      dg.loc = where;
      dg.message = "the CSV of this run may take up to " + format_double(need) + " bytes (" +
                   std::to_string(rows) + " rows x " + std::to_string(columns.size()) +
                   " columns x " + std::to_string(kCsvBytesPerValue) +
                   " bytes), more than the " + format_double(free_bytes) +
                   " bytes free in '" + dir + "'";
      dg.hint = "raise output_step, shorten t_end, log fewer signals or write to another --out";
      throw DiagramError(dg);
    }
  }
  f_ = std::fopen(part_.c_str(), "wb");
  if (!f_) throw std::runtime_error("cannot write '" + part_ + "': " + std::strerror(errno));
  const std::size_t row_bytes = columns.size() * kCsvBytesPerValue + 1;
  flush_at_ = std::max<std::size_t>(std::size_t{1} << 20, 4 * row_bytes);
  buf_.reserve(flush_at_ + row_bytes + header);
  append_header(buf_, columns);
}

CsvStream::~CsvStream() {
  if (f_) std::fclose(f_);
  if (!done_) std::remove(part_.c_str());
}

void CsvStream::flush() {
  if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
    throw OutputWriteError("cannot write '" + part_ + "': " + std::strerror(errno));
  buf_.clear();  // keeps the capacity: the stepping loop does not allocate
}

void CsvStream::write_row(std::span<const double> row) {
  ENGINE_DEMAND(f_ != nullptr);
  append_row(buf_, row);
  ++rows_;
  if (buf_.size() >= flush_at_) flush();
}

void CsvStream::commit() {
  finish();
  if (std::rename(part_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(part_.c_str());
    throw std::runtime_error("cannot rename '" + part_ + "' to '" + path_ + "': " + why);
  }
  done_ = true;
}

void CsvStream::finish() {
  ENGINE_DEMAND(f_ != nullptr);
  try {
    flush();
  } catch (const OutputWriteError& e) {
    throw std::runtime_error(e.what());
  }
  const bool ok = std::fflush(f_) == 0;
  const int close_errno = errno;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) {
    std::remove(part_.c_str());
    throw std::runtime_error("cannot write '" + part_ + "': " + std::strerror(close_errno));
  }
}

namespace {

/// Length of the well-formed UTF-8 sequence at s[i] (RFC 3629: no overlong forms, no
/// surrogates, nothing above U+10FFFF), 0 when the byte there does not start one.
std::size_t utf8_sequence(const std::string& s, std::size_t i) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = at(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c >= 0xC2 && c <= 0xDF) n = 2;
  else if (c == 0xE0) n = 3, lo = 0xA0;
  else if (c >= 0xE1 && c <= 0xEC) n = 3;
  else if (c == 0xED) n = 3, hi = 0x9F;
  else if (c >= 0xEE && c <= 0xEF) n = 3;
  else if (c == 0xF0) n = 4, lo = 0x90;
  else if (c >= 0xF1 && c <= 0xF3) n = 4;
  else if (c == 0xF4) n = 4, hi = 0x8F;
  else return 0;
  if (i + n > s.size()) return 0;
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::string json_number(double v) { return std::isfinite(v) ? format_double(v) : "null"; }

std::string json_string(const std::string& s) {
  std::string o = "\"";
  o.reserve(s.size() + 2);
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const std::size_t n = utf8_sequence(s, i);
    if (n == 0) {
      // Not UTF-8 (a Latin-1 file name, a cut sequence): the byte as a lone low surrogate,
      // U+DC80..U+DCFF, as Python's "surrogateescape" does. The text stays valid UTF-8 JSON
      // and keeps every byte: `blocksim rerun` (report/json_read.cpp) and Python's
      // os.fsencode() turn it back into the same byte.
      char b[8];
      std::snprintf(b, sizeof b, "\\udc%02x", static_cast<unsigned>(c));
      o += b;
      ++i;
      continue;
    }
    if (n > 1) {
      o.append(s, i, n);
      i += n;
      continue;
    }
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
    ++i;
  }
  return o + "\"";
}

namespace {
std::string num(double v) {
  return std::isfinite(v) ? format_double(v) : json_string(format_double(v));
}
}  // namespace

std::string metadata_json(const CompiledDiagram& cd, const RunResult& r,
                          const MetadataExtras& extras, const MetadataExtras& json_fields) {
  std::ostringstream o;
  const auto& s = r.settings;
  const auto& st = r.stats;
  const Diagram& d = *cd.source;
  o << "{\n";
  o << "  \"diagram\": " << json_string(cd.file) << ",\n";
  o << "  \"name\": " << json_string(cd.name) << ",\n";
  o << "  \"content_hash\": " << json_string(d.source_hash) << ",\n";
  o << "  \"completed\": " << (r.completed ? "true" : "false") << ",\n";
  o << "  \"interrupted\": " << (r.interrupted ? "true" : "false") << ",\n";
  o << "  \"t_end\": " << num(s.t_end) << ",\n";
  o << "  \"t_reached\": " << num(r.t_reached) << ",\n";
  o << "  \"error\": " << (r.error ? json_string(r.error->what()) : "null") << ",\n";
  o << "  \"solver\": {\n";
  o << "    \"method\": " << json_string(s.solver.method) << ",\n";
  o << "    \"integrator\": " << json_string(r.integrator) << ",\n";
  const solvers::SolverInfo* info = solvers::find_solver(s.solver.method);
  const bool adaptive = info && info->adaptive();
  o << "    \"rtol\": " << (adaptive ? num(s.solver.rtol) : "null") << ",\n";
  o << "    \"atol\": " << (adaptive ? num(s.solver.atol) : "null") << ",\n";
  o << "    \"max_step\": "
    << (adaptive ? (s.solver.max_step > 0 ? num(s.solver.max_step) : "\"unlimited\"") : "null")
    << ",\n";
  o << "    \"step\": " << (adaptive ? "null" : num(s.solver.fixed_step)) << ",\n";
  o << "    \"output_step\": " << num(s.output_step) << "\n";
  o << "  },\n";
  o << "  \"statistics\": {\n";
  o << "    \"steps\": " << st.solver.steps << ",\n";
  o << "    \"rhs_evals\": " << st.solver.rhs_evals << ",\n";
  o << "    \"jac_evals\": " << st.solver.jac_evals << ",\n";
  o << "    \"error_test_failures\": " << st.solver.error_test_failures << ",\n";
  o << "    \"nonlinear_iterations\": " << st.solver.nonlinear_iterations << ",\n";
  o << "    \"nonlinear_conv_failures\": " << st.solver.nonlinear_conv_failures << ",\n";
  o << "    \"root_evals\": " << st.solver.root_evals << ",\n";
  o << "    \"solver_reinits\": " << st.solver.reinits << ",\n";
  o << "    \"major_steps\": " << st.major_steps << ",\n";
  o << "    \"zero_crossing_events\": " << st.zero_crossing_events << ",\n";
  o << "    \"discrete_hits\": " << st.discrete_hits << ",\n";
  o << "    \"engine_rhs_calls\": " << st.rhs_calls << ",\n";
  o << "    \"output_rows\": " << st.output_rows << "\n";
  o << "  },\n";
  o << "  \"wall_seconds\": " << num(st.wall_seconds) << ",\n";
  o << "  \"blocks\": " << cd.num_blocks() << ",\n";
  o << "  \"states\": " << cd.tables.num_x << ",\n";
  o << "  \"columns\": [";
  for (int c = 0; c < r.log.cols(); ++c) o << (c ? ", " : "") << json_string(r.log.columns[c]);
  o << "],\n";
  o << "  \"parameters\": {";
  for (std::size_t i = 0; i < d.params.size(); ++i)
    o << (i ? ", " : "") << json_string(d.params[i].name) << ": " << json_string(d.params[i].value);
  o << "}";
  for (const auto& [k, v] : extras) o << ",\n  " << json_string(k) << ": " << json_string(v);
  for (const auto& [k, v] : json_fields) o << ",\n  " << json_string(k) << ": " << v;
  o << "\n}\n";
  return o.str();
}

}  // namespace engine
