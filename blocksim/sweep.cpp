#include "blocksim/sweep.h"
#include "engine/infra/suggest.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <system_error>
#include <thread>

#include "engine/output/output.h"
#include "engine/output/run_record.h"
#include "engine/infra/sha256.h"
#include "engine/infra/text.h"

namespace blocksim {

namespace {

std::string clip(std::string_view s) { return engine::text::clip(s); }

bool parse_double(std::string_view text, double& out) {
  const std::string s = engine::text::trim(text);
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return *end == '\0' && std::isfinite(out);
}

// Split at commas outside brackets and parentheses.
std::vector<std::string> split_values(std::string_view s) {
  std::vector<std::string> out;
  int depth = 0;
  std::string cur;
  for (char c : s) {
    if (c == '[' || c == '(') ++depth;
    if ((c == ']' || c == ')') && depth > 0) --depth;
    if (c == ',' && depth == 0) {
      out.push_back(engine::text::trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(engine::text::trim(cur));
  return out;
}

bool is_identifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.')) return false;
  return true;
}

}  // namespace

namespace {

// The text a value or path takes in a run name: every character other than [A-Za-z0-9._=+-]
// replaced by '_'.
std::string name_text(std::string s) {
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' ||
          c == '+' || c == '-'))
      c = '_';
  return s;
}

// Whether `t` ends in "__" and one or more digits (the form of the "__<index>" suffix).
bool ends_like_index_suffix(const std::string& t) {
  std::size_t d = 0;
  while (d < t.size() && std::isdigit(static_cast<unsigned char>(t[t.size() - 1 - d]))) ++d;
  return d > 0 && t.size() >= d + 2 && t.compare(t.size() - d - 2, 2, "__") == 0;
}

}  // namespace

std::string default_run_name(const std::string& file,
                             const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string name = std::filesystem::path(file).stem().string();
  if (sets.empty()) return name;
  std::string tail;
  for (const auto& [k, v] : sets) tail += "__" + k + "=" + v;
  tail = name_text(std::move(tail));
  if (tail.size() > 120) tail = tail.substr(0, 100) + "__" + engine::sha256_hex(tail).substr(0, 12);
  return name + tail;
}

Axis parse_axis(std::string_view spec) {
  const std::string where = "--vary " + clip(spec);
  const auto eq = spec.find('=');
  if (eq == std::string_view::npos)
    throw SweepError(where + ": expected PATH=v1,v2,... or PATH=a:step:b");
  Axis a;
  a.spec = std::string(spec);
  a.path = engine::text::trim(spec.substr(0, eq));
  if (a.path.empty()) throw SweepError(where + ": no parameter path before '='");
  const std::string_view rhs = spec.substr(eq + 1);
  if (engine::text::is_blank(rhs)) throw SweepError(where + ": no values after '='");
  const bool range = rhs.find(':') != std::string_view::npos && rhs.find(',') == std::string_view::npos &&
                     rhs.find('[') == std::string_view::npos;
  if (!range) {
    a.values = split_values(rhs);
    for (std::size_t k = 0; k < a.values.size(); ++k)
      if (a.values[k].empty())
        throw SweepError(where + ": value " + std::to_string(k + 1) + " of " +
                         std::to_string(a.values.size()) + " is empty");
    return a;
  }
  std::vector<std::string> parts;
  std::string cur;
  for (char c : rhs) {
    if (c == ':') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  if (parts.size() != 3)
    throw SweepError(where + ": a range is a:step:b (3 numbers), got " +
                     std::to_string(parts.size()) + " parts");
  double v[3];
  const char* names[3] = {"start a", "step", "end b"};
  for (int k = 0; k < 3; ++k)
    if (!parse_double(parts[k], v[k]))
      throw SweepError(where + ": the " + names[k] + " of a:step:b is not a number: '" +
                       clip(engine::text::trim(parts[k])) + "'");
  const double lo = v[0], step = v[1], hi = v[2];
  if (step == 0.0) throw SweepError(where + ": the step must not be 0");
  if ((hi - lo) / step < -1e-9)
    throw SweepError(where + ": the step " + engine::format_double(step) + " goes away from b = " +
                     engine::format_double(hi) + " (use a " + (step > 0 ? "negative" : "positive") +
                     " step, or swap a and b)");
  const double n = std::floor((hi - lo) / step + 1e-9) + 1;
  if (!(n <= static_cast<double>(kMaxAxisValues)))
    throw SweepError(where + ": " + engine::format_double(n) + " values, more than the " +
                     std::to_string(kMaxAxisValues) + " an axis may have");
  for (long k = 0; k < static_cast<long>(n); ++k) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.15g", lo + static_cast<double>(k) * step);
    a.values.push_back(engine::format_double(std::strtod(buf, nullptr)));
  }
  return a;
}

NamedMetric parse_named_metric(std::string_view spec) {
  const auto eq = spec.find('=');
  const std::string where = "--metric " + clip(spec);
  if (eq == std::string_view::npos) throw SweepError(where + ": expected NAME=EXPR");
  const std::string name = engine::text::trim(spec.substr(0, eq));
  if (!is_identifier(name))
    throw SweepError(where + ": the name '" + clip(name) +
                     "' is not a column name ([A-Za-z_][A-Za-z0-9_.]*)");
  try {
    return NamedMetric{name, engine::Metric::parse(spec.substr(eq + 1))};
  } catch (const engine::MetricError& e) {
    throw SweepError("--metric " + name + ": " + e.what());
  }
}

Grid::Grid(std::vector<Axis> axes, bool zip) : axes_(std::move(axes)), zip_(zip) {
  if (axes_.empty()) throw SweepError("a sweep needs at least one --vary PATH=VALUES");
  for (std::size_t i = 0; i < axes_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (axes_[i].path == axes_[j].path)
        throw SweepError("--vary " + clip(axes_[i].path) + " is given twice (--vary " +
                         clip(axes_[j].spec) + " and --vary " + clip(axes_[i].spec) + ")");
  if (zip_) {
    const std::size_t n = axes_.front().values.size();
    for (const auto& a : axes_)
      if (a.values.size() != n) {
        std::string lengths;
        for (const auto& b : axes_)
          lengths += (lengths.empty() ? "" : ", ") + clip(b.path) + " has " +
                     std::to_string(b.values.size());
        throw SweepError("--zip pairs the axes value by value, so they need the same length: " +
                         lengths);
      }
    size_ = static_cast<long>(n);
  } else {
    double total = 1;
    for (const auto& a : axes_) total *= static_cast<double>(a.values.size());
    if (total > static_cast<double>(kMaxPoints))
      throw SweepError("the grid has " + engine::format_double(total) + " points, more than " +
                       std::to_string(kMaxPoints));
    size_ = static_cast<long>(total);
  }
  // Values whose name could be another point's (see point_run_name in sweep.h): a run-name text
  // shared with another value of the same axis; on an axis before the last, a text holding the
  // separator of a later axis ("__<path>="); on the last axis, a text ending like the "__<index>"
  // suffix. One hashed pass per axis.
  for (std::size_t i = 0; i < axes_.size(); ++i) {
    const auto& a = axes_[i];
    std::vector<std::string> later;
    for (std::size_t j = i + 1; j < axes_.size(); ++j)
      later.push_back("__" + name_text(axes_[j].path) + "=");
    std::map<std::string, int> seen;
    std::vector<std::string> text;
    for (const auto& v : a.values) text.push_back(name_text(v));
    for (const auto& t : text) ++seen[t];
    std::vector<char> c;
    for (const auto& t : text) {
      bool ambiguous = seen[t] > 1;
      if (i + 1 == axes_.size()) ambiguous = ambiguous || ends_like_index_suffix(t);
      for (const auto& sep : later) ambiguous = ambiguous || t.find(sep) != std::string::npos;
      c.push_back(ambiguous);
    }
    collides_.push_back(std::move(c));
  }
}

std::vector<std::size_t> Grid::value_indices(long index) const {
  ENGINE_DEMAND(index >= 0 && index < size_);
  std::vector<std::size_t> out(axes_.size());
  long rest = index;
  for (std::size_t i = axes_.size(); i-- > 0;) {
    const long n = static_cast<long>(axes_[i].values.size());
    out[i] = static_cast<std::size_t>(zip_ ? index : rest % n);
    if (!zip_) rest /= n;
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> Grid::point(long index) const {
  const auto k = value_indices(index);
  std::vector<std::pair<std::string, std::string>> out(axes_.size());
  for (std::size_t i = 0; i < axes_.size(); ++i) out[i] = {axes_[i].path, axes_[i].values[k[i]]};
  return out;
}

bool Grid::name_collides(long index) const {
  const auto k = value_indices(index);
  for (std::size_t i = 0; i < axes_.size(); ++i)
    if (collides_[i][k[i]]) return true;
  return false;
}

std::vector<std::string> Grid::paths() const {
  std::vector<std::string> out;
  for (const auto& a : axes_) out.push_back(a.path);
  return out;
}

Model prepare_base(const Sweep& sweep, Options options) {
  Model base = Model::load(sweep.file, std::move(options));
  for (const auto& [k, v] : sweep.sets) base.set(k, v);
  for (const auto& a : sweep.axes) {
    if (base.parameters().find(a.path)) continue;
    // Not in the table: maybe a block attribute the file leaves at its default. A trial set of
    // the first value tells (the loader names unknown paths with suggestions).
    try {
      Model trial = base;
      trial.set(a.path, a.values.front());
    } catch (const engine::DiagramError& e) {
      throw SweepError("--vary " + clip(a.spec) + ": " + e.what());
    }
  }
  check_metrics(sweep, base);
  return base;
}

void check_metrics(const Sweep& sweep, const Model& base) {
  std::vector<std::string> logged{"t"};
  for (const auto& ls : base.compiled()->logs)
    logged.insert(logged.end(), ls.columns.begin(), ls.columns.end());
  for (const auto& m : sweep.metrics) {
    for (const auto& c : m.metric.columns()) {
      if (std::find(logged.begin(), logged.end(), c) != logged.end()) continue;
      std::string msg = "--metric " + m.name + ": metric \"" + clip(m.metric.text()) +
                        "\": unknown column " + engine::text::quote(c);
      const auto close = engine::closest_names(
          c, logged, std::max(2, static_cast<int>(c.size()) / 3), 1);
      msg += close.empty() ? " (columns: " + engine::text::list(logged) + ")"
                           : " (" + engine::did_you_mean(close) + ")";
      throw SweepError(msg);
    }
  }
  for (std::size_t i = 0; i < sweep.metrics.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (sweep.metrics[i].name == sweep.metrics[j].name)
        throw SweepError("--metric " + sweep.metrics[i].name + " is given twice");
}

std::string point_run_name(const Sweep& sweep, const Grid& grid, long index) {
  const std::string name = default_run_name(sweep.file, grid.point(index));
  return grid.name_collides(index) ? name + "__" + std::to_string(index) : name;
}

const char* status_name(PointStatus s) {
  switch (s) {
    case PointStatus::kCompleted: return "completed";
    case PointStatus::kFailed: return "failed";
    case PointStatus::kError: return "error";
  }
  return "error";
}

PointResult run_point(const Model& base, const Sweep& sweep, const Grid& grid, long index,
                      const std::atomic<bool>* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  PointResult r;
  r.index = index;
  r.params = grid.point(index);
  r.name = point_run_name(sweep, grid, index);
  r.metrics.assign(sweep.metrics.size(), std::numeric_limits<double>::quiet_NaN());
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  try {
    Model m = base;
    for (const auto& [path, value] : r.params) m.set(path, value);
    const engine::RunSettings rs =
        engine::resolve_settings(m.diagram().settings, sweep.settings, sweep.file);
    engine::Simulation sim(m.compiled(), rs);
    engine::check_output_cap(sim.columns(), sim.time_grid().rows(), sweep.max_output_bytes, rs.loc);
    sim.set_stop_flag(stop);
    engine::RunResult run = sim.run();
    r.interrupted = run.interrupted;
    if (run.completed) {
      r.status = PointStatus::kCompleted;
    } else {
      r.status = PointStatus::kFailed;
      r.message = run.error ? run.error->what() : "the run did not complete";
    }
    for (std::size_t i = 0; i < sweep.metrics.size(); ++i) {
      try {
        r.metrics[i] = sweep.metrics[i].metric.evaluate(run.log);
      } catch (const engine::MetricError& e) {
        r.message += (r.message.empty() ? "" : "; ") + sweep.metrics[i].name + ": " + e.what();
      }
    }
    r.run = std::move(run);
    r.model = std::move(m);
  } catch (const std::exception& e) {
    r.status = PointStatus::kError;
    r.message = e.what();
    r.run.reset();
    r.model.reset();
  }
  r.wall_s = wall();
  return r;
}

void run_points(const Model& base, const Sweep& sweep, const Grid& grid,
                const std::vector<long>& indices, int jobs,
                const std::function<void(PointResult&&)>& done, const std::atomic<bool>* stop) {
  jobs = effective_jobs(jobs, indices.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      if (abort.load() || (stop && stop->load())) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= indices.size()) return;
      PointResult r = run_point(base, sweep, grid, indices[k], stop);
      try {
        done(std::move(r));
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        abort.store(true);
        return;
      }
    }
  };
  if (jobs == 1) {
    worker();
  } else {
    // A thread the system cannot start (a process or memory limit) stops the sweep with an
    // error: the points already started finish, no new one starts.
    std::vector<std::thread> threads;
    std::string start_error;
    threads.reserve(static_cast<std::size_t>(jobs));
    for (int j = 0; j < jobs; ++j) {
      try {
        threads.emplace_back(worker);
      } catch (const std::system_error& e) {
        abort.store(true);
        start_error = "cannot start thread " + std::to_string(j + 1) + " of " +
                      std::to_string(jobs) + " for the sweep's runs (" + e.code().message() +
                      "); the sweep was stopped: run it with fewer jobs";
        break;
      }
    }
    for (auto& t : threads) t.join();
    if (!start_error.empty() && !error) throw SweepError(start_error);
  }
  if (error) std::rethrow_exception(error);
}

int hardware_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int effective_jobs(int requested, std::size_t points) {
  const int hw = hardware_threads();
  const int jobs = requested <= 0 ? hw : std::min(requested, hw);
  return static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(1, points)));
}

void write_point_files(const std::string& dir, const Sweep& sweep, const PointResult& r,
                       const std::vector<std::string>& argv, const std::string& start_time,
                       bool write_csv) {
  ENGINE_DEMAND(r.run && r.model);
  const std::string base = (std::filesystem::path(dir) / r.name).string();
  engine::RecordInfo info;
  info.run_name = r.name;
  info.start_time = start_time;
  info.argv = argv;
  info.overrides = r.model->overrides();
  std::string cmdline = "blocksim";
  for (const auto& a : argv) cmdline += " " + a;
  engine::MetadataExtras extras{{"command", cmdline}, {"sweep_index", std::to_string(r.index)}};
  auto fields = engine::record_fields(r.model->diagram(), info);
  // Both files under temporary names, then renamed together (results first, metadata last)
  // under the directory's lock, as `blocksim run` does: the JSON names its CSV by SHA-256.
  std::vector<std::pair<std::string, std::string>> commit;
  try {
    if (write_csv) {
      const std::string csv = engine::csv_text(r.run->log);
      fields.emplace_back("csv_sha256", engine::json_string(engine::sha256_hex(csv)));
      commit.emplace_back(engine::write_part(base + ".csv", csv), base + ".csv");
    }
    const std::string json = engine::metadata_json(*r.model->compiled(), *r.run, extras, fields);
    commit.emplace_back(engine::write_part(base + ".json", json), base + ".json");
  } catch (...) {
    for (const auto& [part, path] : commit) std::remove(part.c_str());
    throw;
  }
  engine::commit_parts(commit);
  (void)sweep;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string manifest_header(const Sweep& sweep) {
  std::string h = "index,run";
  for (const auto& a : sweep.axes) h += "," + csv_field(a.path);
  h += ",status,wall_s";
  for (const auto& m : sweep.metrics) h += "," + csv_field(m.name);
  return h + ",message\n";
}

std::string manifest_row(const Sweep& sweep, const PointResult& r) {
  std::string row = std::to_string(r.index) + "," + csv_field(r.name);
  for (const auto& p : r.params) row += "," + csv_field(p.second);
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.6f", r.wall_s);
  row += std::string(",") + status_name(r.status) + "," + wall;
  for (std::size_t i = 0; i < sweep.metrics.size(); ++i)
    row += "," + engine::format_double(i < r.metrics.size() ? r.metrics[i]
                                                            : std::numeric_limits<double>::quiet_NaN());
  // One line per run: a multi-line message keeps its lines joined by " | ".
  std::string msg;
  for (std::size_t i = 0; i < r.message.size(); ++i) {
    const char c = r.message[i];
    if (c == '\n') {
      msg += " | ";
      while (i + 1 < r.message.size() && r.message[i + 1] == ' ') ++i;
    } else if (c != '\r') {
      msg += c;
    }
  }
  return row + "," + csv_field(msg) + "\n";
}

std::string manifest_csv(const Sweep& sweep, std::vector<const PointResult*> rows) {
  std::sort(rows.begin(), rows.end(),
            [](const PointResult* a, const PointResult* b) { return a->index < b->index; });
  std::string out = manifest_header(sweep);
  for (const auto* r : rows) out += manifest_row(sweep, *r);
  return out;
}

std::string fingerprint(const Sweep& sweep, const Model& base) {
  std::ifstream in(sweep.file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::string canon = "file_sha256=" + engine::sha256_hex(text.str()) + "\n";
  canon += "content_hash=" + base.diagram().source_hash + "\n";
  for (const auto& a : sweep.axes) {
    canon += "vary=" + a.path;
    for (const auto& v : a.values) canon += "\x1f" + v;
    canon += "\n";
  }
  canon += std::string("zip=") + (sweep.zip ? "1" : "0") + "\n";
  for (const auto& [k, v] : sweep.sets) canon += "set=" + k + "=" + v + "\n";
  const auto& s = sweep.settings;
  auto num = [](const std::optional<double>& d) { return d ? engine::format_double(*d) : "-"; };
  canon += "t_end=" + num(s.t_end) + " output_step=" + num(s.output_step) +
           " solver=" + s.solver.value_or("-") + " rtol=" + num(s.rtol) + " atol=" + num(s.atol) +
           " max_step=" + num(s.max_step) + " step=" + num(s.step) +
           " restart=" + s.restart.value_or("-") + " linear_solver=" + s.linear_solver.value_or("-") +
           "\n";
  for (const auto& m : sweep.metrics) canon += "metric=" + m.name + "=" + m.metric.text() + "\n";
  return engine::sha256_hex(canon);
}

}  // namespace blocksim
