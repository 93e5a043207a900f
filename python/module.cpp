// The compiled part of the Python module (`blocksim._blocksim`); python/blocksim/__init__.py
// wraps it. Logged columns are numpy views of the run's Log (row-major, so a column is a
// strided view); each array's base is the Result, which keeps the Log alive.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>
#include <pugixml.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "blocks/register_all.h"
#include "engine/infra/suggest.h"
#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include "engine/analysis/trim.h"
#include "engine/output/metrics.h"
#include "engine/loading/expression.h"
#include "engine/output/output.h"
#include "engine/loading/parameters.h"
#include "engine/loading/datasheet.h"
#include "engine/model/registry.h"
#include "engine/output/run_record.h"
#include "engine/infra/text.h"
#include "engine/loading/plugins.h"
#include "engine/loading/xml_loader.h"
#include "engine/output/mat_output.h"
#include "python/interruptible.h"
#include "engine/infra/lti.h"
#include "python/animate.h"

namespace py = pybind11;

namespace {

PyObject* g_diagram_error = nullptr;
PyObject* g_simulation_error = nullptr;
PyObject* g_metric_error = nullptr;
PyObject* g_sweep_error = nullptr;

const engine::Registry& registry() {
  static const engine::Registry reg = [] {
    engine::Registry r;
    blocks::register_all(r);
    return r;
  }();
  return reg;
}

// The built-in types and those of the block plugins `plugins` (blocks(plugins=...), doc(...)):
// the built-in registry itself when there are none. A bad plugin is a DiagramError located at
// "plugins".
std::shared_ptr<const engine::Registry> registry_with(const std::vector<std::string>& plugins) {
  if (plugins.empty()) return std::shared_ptr<const engine::Registry>(&registry(), [](auto*) {});
  auto r = std::make_shared<engine::Registry>(registry());
  for (const auto& file : plugins) {
    try {
      engine::add_plugin_types(*r, *engine::load_block_plugin(file));
    } catch (const engine::PluginError& e) {
      engine::Diagnostic d;
      d.loc = engine::SourceLoc{"plugins", 0, 0};
      d.message = e.what();
      throw engine::DiagramError(std::move(d));
    }
  }
  return r;
}

// One finished (or stopped) run: the log, the settings it ran with and its JSON record.
struct RunOutput {
  engine::RunResult result;
  std::shared_ptr<const engine::CompiledDiagram> compiled;
  std::string json;
  std::string run_name;
  std::vector<std::pair<std::string, std::string>> record;  // for the .mat run struct
};

using ResultPtr = std::shared_ptr<RunOutput>;

int column_index(const RunOutput& r, const std::string& name) { return r.result.log.find(name); }

py::array column_view(const py::object& self, int col, int ncols_view) {
  auto& r = *self.cast<ResultPtr>();
  const auto& log = r.result.log;
  const py::ssize_t rows = log.rows();
  const py::ssize_t stride = static_cast<py::ssize_t>(log.columns.size() * sizeof(double));
  const double* ptr = log.data.empty() ? nullptr : log.data.data() + col;
  py::array a;
  if (ncols_view == 0)
    a = py::array(py::dtype::of<double>(), {rows}, {stride}, ptr, self);
  else
    a = py::array(py::dtype::of<double>(), {rows, static_cast<py::ssize_t>(ncols_view)},
                  {stride, static_cast<py::ssize_t>(sizeof(double))}, ptr, self);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::array result_getitem(const py::object& self, const std::string& name) {
  auto& r = *self.cast<ResultPtr>();
  const int c = column_index(r, name);
  if (c >= 0) return column_view(self, c, 0);
  // A vector signal: its element columns name[1], name[2], ... are adjacent.
  const int first = column_index(r, name + "[1]");
  if (first >= 0) {
    int n = 1;
    while (column_index(r, name + "[" + std::to_string(n + 1) + "]") == first + n) ++n;
    return column_view(self, first, n);
  }
  std::string known;
  for (const auto& k : r.result.log.columns) known += (known.empty() ? "" : ", ") + k;
  const auto near = engine::closest_names(name, r.result.log.columns, 3);
  throw py::key_error("no logged column '" + name + "'" +
                      (near.empty() ? "" : " (" + engine::did_you_mean(near) + ")") +
                      "; columns: " + known);
}

py::dict stats_dict(const engine::RunResult& r) {
  py::dict d;
  const auto& s = r.stats;
  d["steps"] = s.solver.steps;
  d["rhs_evals"] = s.solver.rhs_evals;
  d["major_steps"] = s.major_steps;
  d["zero_crossing_events"] = s.zero_crossing_events;
  d["discrete_hits"] = s.discrete_hits;
  d["rhs_calls"] = s.rhs_calls;
  d["output_rows"] = s.output_rows;
  d["wall_seconds"] = s.wall_seconds;
  d["t_reached"] = r.t_reached;
  d["integrator"] = r.integrator;
  return d;
}

// --- Python values as engine texts, each wrong type a TypeError naming the argument ---------

std::string type_name(const py::handle& v) {
  return py::str(py::type::of(v).attr("__name__")).cast<std::string>();
}

[[noreturn]] void type_error(const std::string& where, const std::string& expected,
                             const py::handle& got) {
  throw py::type_error(where + ": expected " + expected + ", got " + type_name(got));
}

// A real number: int, float, bool or a numpy scalar (anything numbers.Real takes).
bool is_real(const py::handle& v) {
  if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v)) return false;
  if (PyFloat_Check(v.ptr()) || PyLong_Check(v.ptr())) return true;
  static const py::object real = py::module_::import("numbers").attr("Real");
  return py::isinstance(v, real);
}

double real_of(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? 1.0 : 0.0;
  return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
}

std::string text_of(const py::handle& v, const std::string& where) {
  if (!py::isinstance<py::str>(v)) type_error(where, "a string", v);
  return v.cast<std::string>();
}

// The elements of a list, tuple or 1-D/2-D numpy array; nullopt for anything else.
std::optional<std::vector<py::object>> items_of(const py::handle& v) {
  py::object seq = py::reinterpret_borrow<py::object>(v);
  if (py::hasattr(seq, "tolist") && py::hasattr(seq, "ndim")) seq = seq.attr("tolist")();
  if (!py::isinstance<py::list>(seq) && !py::isinstance<py::tuple>(seq)) return std::nullopt;
  std::vector<py::object> out;
  for (auto x : seq) out.push_back(py::reinterpret_borrow<py::object>(x));
  return out;
}

// A value for set(): a number, a string (an expression), a sequence of numbers (a vector,
// "[a b c]") or a sequence of equally long rows of numbers (a matrix, "[a b; c d]").
std::string expression_of(const py::handle& v, const std::string& where) {
  static const char* kExpected =
      "a number, a string expression, a sequence of numbers or a sequence of rows of numbers";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "1" : "0";
  if (is_real(v)) return engine::format_double(real_of(v));
  const auto items = items_of(v);
  if (!items) type_error(where, kExpected, v);
  std::string t = "[";
  std::optional<std::size_t> width;
  for (std::size_t i = 0; i < items->size(); ++i) {
    const py::object& x = (*items)[i];
    if (is_real(x)) {
      if (width && *width) type_error(where, "rows of numbers, not numbers and rows", v);
      width = 0;
      t += (i ? " " : "") + engine::format_double(real_of(x));
      continue;
    }
    const auto row = items_of(x);
    if (!row || row->empty()) type_error(where, kExpected, x);
    if (width && *width != row->size())
      throw py::type_error(where + ": expected rows of the same length, got rows of " +
                           std::to_string(*width) + " and " + std::to_string(row->size()));
    width = row->size();
    t += i ? "; " : "";
    for (std::size_t j = 0; j < row->size(); ++j) {
      if (!is_real((*row)[j])) type_error(where, "a number in each row", (*row)[j]);
      t += (j ? " " : "") + engine::format_double(real_of((*row)[j]));
    }
  }
  return t + "]";
}

using Pairs = std::vector<std::pair<std::string, std::string>>;

// {path: value} (None: none) as (path, expression text) pairs.
Pairs sets_of(const py::object& set, const std::string& where) {
  Pairs out;
  if (set.is_none()) return out;
  if (!py::hasattr(set, "items") || py::isinstance<py::str>(set))
    type_error(where + "(set=...)", "a dict {path: value}", set);
  for (auto kv : set.attr("items")()) {
    const auto pair = kv.cast<py::tuple>();
    const std::string key = text_of(pair[0], where + "(set={...}): a path");
    out.emplace_back(key, expression_of(pair[1], where + "(set={'" + key + "': ...})"));
  }
  return out;
}

// The run settings a Python call may override, each with the `blocksim run` flag that sets it:
// one table for reading the keyword arguments and for writing the record's argv.
struct SettingField {
  const char* key;
  const char* flag;
  std::optional<double> engine::SimSettings::*number;
  std::optional<std::string> engine::SimSettings::*text;
};
constexpr SettingField kSettingFields[] = {
    {"t_end", "--t-end", &engine::SimSettings::t_end, nullptr},
    {"solver", "--solver", nullptr, &engine::SimSettings::solver},
    {"rtol", "--rtol", &engine::SimSettings::rtol, nullptr},
    {"atol", "--atol", &engine::SimSettings::atol, nullptr},
    {"output_step", "--output-step", &engine::SimSettings::output_step, nullptr},
    {"max_step", "--max-step", &engine::SimSettings::max_step, nullptr},
    {"step", "--step", &engine::SimSettings::step, nullptr},
    {"restart", "--restart", nullptr, &engine::SimSettings::restart},
    {"linear_solver", "--linear-solver", nullptr, &engine::SimSettings::linear_solver},
};

// Keyword arguments (None: the file's setting) as SimSettings; an unknown key or a wrong type
// is a TypeError naming `where`(key=...).
engine::SimSettings settings_of(const py::dict& kw, const std::string& where) {
  engine::SimSettings s;
  for (auto kv : kw) {
    const auto key = text_of(kv.first, where + ": a setting name");
    const SettingField* f = nullptr;
    for (const auto& c : kSettingFields)
      if (key == c.key) f = &c;
    if (!f) {
      std::vector<std::string> known;
      for (const auto& c : kSettingFields) known.emplace_back(c.key);
      throw py::type_error(where + ": unknown run setting '" + key + "' (known: " +
                           engine::text::list(known) + ")");
    }
    if (kv.second.is_none()) continue;
    const std::string arg = where + "(" + key + "=...)";
    if (f->number) {
      if (py::isinstance<py::bool_>(kv.second) || !is_real(kv.second))
        type_error(arg, "a number", kv.second);
      s.*(f->number) = real_of(kv.second);
    } else {
      s.*(f->text) = text_of(kv.second, arg);
    }
  }
  return s;
}

// Messages of the library name things as the command line does (`--set`, `--t-end`, `--vary`,
// ...); raised from Python they name the keyword arguments instead.
std::string python_terms(std::string msg) {
  // A flag is replaced where it starts a word: "--set" but not "my--set.xml".
  static const std::pair<const char*, const char*> kTerms[] = {
      {"--set: unknown parameter", "unknown parameter"},
      {"with --include-path DIR \\(repeatable\\) or BLOCKSIM_PATH=DIR1:DIR2 "
       "\\(LoadOptions::include_paths from C\\+\\+\\)",
       "with blocksim.load(..., include_path=[DIR, ...]) or BLOCKSIM_PATH=DIR1:DIR2"},
      {"the --include-path and BLOCKSIM_PATH", "the include_path and BLOCKSIM_PATH"},
      {"a sweep needs at least one --vary PATH=VALUES", "a sweep needs at least one path in its grid"},
      {"--vary ", "grid "},
      {"--metric ", "metric "},
      {"--zip pairs", "zip=True pairs"},
      {"another --out", "another file"},
      {"--t-end", "t_end="},
      {"--output-step", "output_step="},
      {"--max-step", "max_step="},
      {"--linear-solver", "linear_solver="},
      {"--solver", "solver="},
      {"--rtol", "rtol="},
      {"--atol", "atol="},
      {"--step", "step="},
      {"--restart", "restart="},
      {"--log-state", "log_state="},
      {"--log", "log="},
      {"--set", "set="},
  };
  static const std::vector<std::regex> kPatterns = [] {
    std::vector<std::regex> out;
    for (const auto& t : kTerms) out.emplace_back(std::string("(^|[^A-Za-z0-9_-])") + t.first);
    return out;
  }();
  for (std::size_t i = 0; i < kPatterns.size(); ++i)
    msg = std::regex_replace(msg, kPatterns[i], std::string("$1") + kTerms[i].second);
  static const std::regex params_hint("`blocksim params [^`\n]*` lists");
  msg = std::regex_replace(msg, params_hint, "Model.params lists");
  // The extra logs of a run (blocksim::Options::logs, log_states) are located at "log".
  static const std::regex log_state("^log-state: (log state: )?");
  static const std::regex log("^log: ");
  msg = std::regex_replace(msg, log_state, "Model.run(log_state=...): ");
  return std::regex_replace(msg, log, "Model.run(log=...): ");
}

// Overrides as "path=value" texts, and texts joined: the record's --set arguments, its
// "overrides" field and its command line all come from these.
std::vector<std::string> assignments(const Pairs& sets) {
  std::vector<std::string> out;
  for (const auto& [k, v] : sets) out.push_back(k + "=" + v);
  return out;
}
std::string joined(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const auto& p : parts) {
    if (!out.empty()) out += sep;
    out += p;
  }
  return out;
}

// The `blocksim run` command line that repeats a run: file, --set for every override, a flag
// for every setting given.
std::vector<std::string> run_argv(const std::string& file, const Pairs& sets,
                                  const engine::SimSettings& s, const blocksim::Options& o) {
  std::vector<std::string> argv{"run", file};
  for (const auto& a : assignments(sets)) argv.insert(argv.end(), {"--set", a});
  for (const auto& d : o.include_paths) argv.insert(argv.end(), {"--include-path", d});
  for (const auto& p : o.plugins) argv.insert(argv.end(), {"--plugin", p});
  for (const auto& [addr, name] : o.logs)
    argv.insert(argv.end(), {"--log", name == addr ? addr : addr + "=" + name});
  for (const auto& id : o.log_states) argv.insert(argv.end(), {"--log-state", id});
  for (const auto& f : kSettingFields) {
    if (f.number && s.*(f.number)) argv.insert(argv.end(), {f.flag, engine::format_double(*(s.*(f.number)))});
    if (f.text && s.*(f.text)) argv.insert(argv.end(), {f.flag, *(s.*(f.text))});
  }
  return argv;
}

// A finished run of `m` as a Result: the log and the record `blocksim run` would write.
ResultPtr make_output(const blocksim::Model& m, const std::string& file, engine::RunResult run,
                      const std::string& run_name, const engine::SimSettings& s,
                      const std::string& start_time, const engine::MetadataExtras& more = {}) {
  auto out = std::make_shared<RunOutput>();
  out->result = std::move(run);
  out->compiled = m.compiled();
  out->run_name = run_name;
  const Pairs& sets = m.overrides();
  engine::RecordInfo info;
  info.run_name = run_name;
  info.start_time = start_time;
  info.argv = run_argv(file, sets, s, m.options());
  info.overrides = sets;
  engine::MetadataExtras extras{{"command", "blocksim " + joined(info.argv, " ")}};
  extras.insert(extras.end(), more.begin(), more.end());
  const auto fields = engine::record_fields(m.diagram(), info);
  out->json = engine::metadata_json(*out->compiled, out->result, extras, fields);
  const std::string ov = joined(assignments(sets), "; ");
  const std::string method =
      engine::resolve_settings(m.diagram().settings, s, file).solver.method;
  out->record = {{"diagram", out->compiled->file}, {"name", out->compiled->name},
                 {"run_name", run_name}, {"blocksim_version", engine::blocksim_version()},
                 {"source_commit", engine::blocksim_source_commit()}, {"start_time", start_time},
                 {"completed", out->result.completed ? "true" : "false"},
                 {"solver", method}, {"overrides", ov}, {"json", out->json}};
  return out;
}

struct PyModel {
  blocksim::Model model;
  std::string file;
};

// Runs `work` on this thread (one Python does not know) from inside a Python frame, with the
// GIL released: the blocks written in Python that the work calls (python/python_block.cpp)
// then reuse this thread's Python frame stack, which CPython otherwise maps and unmaps again
// at every call (it frees a thread's frame stack whenever its outermost Python call returns).
void run_in_python_frame(const std::function<void()>& work) {
  py::gil_scoped_acquire gil;
  std::exception_ptr error;
  py::cpp_function body([&] {
    py::gil_scoped_release release;
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
  });
  py::module_::import("blocksim._pyblock").attr("call")(body);
  if (error) std::rethrow_exception(error);
}

// pyinterrupt::run of `work` inside a Python frame (blocks written in Python may run in it).
void run_interruptible(const std::function<void()>& work, std::atomic<bool>& stop,
                       PyObject* pending[3]) {
  pyinterrupt::run([&] { run_in_python_frame(work); }, stop, pending);
}

// Raise the fetched KeyboardInterrupt with `attr` = `value` attached.
[[noreturn]] void raise_pending(PyObject* pending[3], const char* attr, const py::object& value) {
  PyErr_NormalizeException(&pending[0], &pending[1], &pending[2]);
  if (pending[1]) PyObject_SetAttrString(pending[1], attr, value.ptr());
  PyErr_Restore(pending[0], pending[1], pending[2]);
  throw py::error_already_set();
}

py::object run_model(const PyModel& pm, const py::dict& settings, const py::object& set,
                     bool raise_on_error, const Pairs& logs,
                     const std::vector<std::string>& log_states, double max_output) {
  const engine::SimSettings s = settings_of(settings, "Model.run");
  blocksim::Model m = pm.model;  // shares the compiled model; set() below swaps in a new one
  m.set(sets_of(set, "Model.run"));  // in turn, or in one load when one alone does not load
  if (!logs.empty() || !log_states.empty()) m = m.with_logs(logs, log_states);
  const engine::RunSettings rs = engine::resolve_settings(m.diagram().settings, s, pm.file);
  const std::string start_time = engine::utc_now_iso8601();

  std::atomic<bool> stop{false};
  PyObject* pending[3] = {nullptr, nullptr, nullptr};
  engine::RunResult run;
  run_interruptible(
      [&] {
        engine::Simulation sim(m.compiled(), rs);
        engine::check_output_cap(sim.columns(), sim.time_grid().rows(), max_output, rs.loc);
        sim.set_stop_flag(&stop);
        run = sim.run();
      },
      stop, pending);

  const std::string name = blocksim::default_run_name(pm.file, m.overrides());
  py::object res = py::cast(make_output(m, pm.file, std::move(run), name, s, start_time));
  const auto& r = res.cast<ResultPtr>()->result;
  if (pending[0]) raise_pending(pending, "result", res);  // Ctrl-C: the partial result
  if (!r.completed && raise_on_error) {
    py::object exc = py::reinterpret_borrow<py::object>(g_simulation_error)(
        python_terms(r.error->what()));
    exc.attr("result") = res;
    PyErr_SetObject(g_simulation_error, exc.ptr());
    throw py::error_already_set();
  }
  return res;
}

// A sweep specification (blocksim/sweep.h) built from Python values.
struct PySweep {
  blocksim::Sweep sweep;
  blocksim::Grid grid;
};

// grid: [(path, values)], values a "a:step:b" / "v1,v2" string or a sequence of values.
PySweep make_sweep(const std::string& file, const py::list& axes, bool zip, const py::object& set,
                   const py::dict& settings, const py::list& metrics, double max_output) {
  blocksim::Sweep s;
  s.max_output_bytes = max_output;
  s.file = file;
  s.zip = zip;
  s.sets = sets_of(set, "sweep");
  s.settings = settings_of(settings, "sweep");
  for (auto item : axes) {
    auto pv = item.cast<py::tuple>();
    const auto path = pv[0].cast<std::string>();
    if (py::isinstance<py::str>(pv[1])) {
      s.axes.push_back(blocksim::parse_axis(path + "=" + pv[1].cast<std::string>()));
      continue;
    }
    blocksim::Axis a;
    a.path = path;
    a.spec = path + "=";
    const auto values = items_of(pv[1]);
    if (!values) type_error("sweep(grid={'" + path + "': ...})", "a sequence of values or a string", pv[1]);
    for (const auto& v : *values) {
      a.values.push_back(expression_of(v, "sweep(grid={'" + path + "': [...]})"));
      a.spec += (a.values.size() > 1 ? "," : "") + a.values.back();
    }
    if (a.values.empty()) throw blocksim::SweepError("grid '" + path + "': no values");
    s.axes.push_back(std::move(a));
  }
  for (auto m : metrics) s.metrics.push_back(blocksim::parse_named_metric(m.cast<std::string>()));
  blocksim::Grid g(s.axes, s.zip);
  return PySweep{std::move(s), std::move(g)};
}

// One row of the table: (index, run, values, status, wall_s, metrics, message, interrupted,
// Result or None).
py::tuple row_of(const PySweep& ps, blocksim::PointResult& r, bool keep) {
  py::list values;
  for (const auto& p : r.params) values.append(p.second);
  py::object run = py::none();
  if (keep && r.run && r.model)
    run = py::cast(make_output(*r.model, ps.sweep.file, std::move(*r.run), r.name,
                               ps.sweep.settings, engine::utc_now_iso8601(),
                               {{"sweep_index", std::to_string(r.index)}}));
  return py::make_tuple(r.index, r.name, values, blocksim::status_name(r.status), r.wall_s,
                        r.metrics, r.message, r.interrupted, run);
}

// Run `indices` (all points when None) of the sweep on `jobs` threads sharing `base`; returns the
// rows sorted by index. Ctrl-C raises KeyboardInterrupt with `.rows` the finished ones.
py::list sweep_points(const PySweep& ps, const PyModel& base, const py::object& indices, int jobs,
                      bool keep) {
  std::vector<long> idx;
  if (indices.is_none()) {
    for (long i = 0; i < ps.grid.size(); ++i) idx.push_back(i);
  } else {
    idx = indices.cast<std::vector<long>>();
    for (long i : idx)
      if (i < 0 || i >= ps.grid.size())
        throw py::index_error("point " + std::to_string(i) + " is outside the grid of " +
                              std::to_string(ps.grid.size()) + " points");
  }
  std::mutex mu;
  std::vector<blocksim::PointResult> done;
  std::atomic<bool> stop{false};
  PyObject* pending[3] = {nullptr, nullptr, nullptr};
  const auto finished = [&](blocksim::PointResult&& r) {
    if (!keep) r.run.reset();
    std::lock_guard<std::mutex> lock(mu);
    done.push_back(std::move(r));
  };
  run_interruptible(
      [&] {
        const int threads = blocksim::effective_jobs(jobs, idx.size());
        if (threads == 1) {
          blocksim::run_points(base.model, ps.sweep, ps.grid, idx, 1, finished, &stop);
          return;
        }
        // run_points' workers, each on a thread that runs inside a Python frame (as the run's
        // own thread does, run_in_python_frame): one point at a time from a shared counter.
        std::atomic<std::size_t> next{0};
        std::mutex error_mutex;
        std::exception_ptr error;
        const auto worker = [&] {
          try {
            run_in_python_frame([&] {
              for (;;) {
                if (stop.load()) return;
                const std::size_t k = next.fetch_add(1);
                if (k >= idx.size()) return;
                blocksim::run_points(base.model, ps.sweep, ps.grid, {idx[k]}, 1, finished, &stop);
              }
            });
          } catch (...) {
            std::lock_guard<std::mutex> lock(error_mutex);
            if (!error) error = std::current_exception();
            next.store(idx.size());
          }
        };
        std::vector<std::thread> pool;
        std::string start_error;
        for (int j = 0; j < threads; ++j) {
          try {
            pool.emplace_back(worker);
          } catch (const std::system_error& e) {
            next.store(idx.size());
            start_error = "cannot start thread " + std::to_string(j + 1) + " of " +
                          std::to_string(threads) + " for the sweep's runs (" +
                          e.code().message() + "); the sweep was stopped: run it with fewer jobs";
            break;
          }
        }
        for (auto& t : pool) t.join();
        if (error) std::rethrow_exception(error);
        if (!start_error.empty()) throw blocksim::SweepError(start_error);
      },
      stop, pending);
  std::sort(done.begin(), done.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  py::list rows;
  for (auto& r : done) rows.append(row_of(ps, r, keep));
  if (pending[0]) raise_pending(pending, "rows", rows);
  return rows;
}

py::list param_entries(const PyModel& pm) {
  py::list out;
  for (const auto& e : pm.model.parameters().entries()) {
    py::dict d;
    d["path"] = e.path;
    d["kind"] = e.kind == engine::ParameterEntry::Kind::kParam ? "param" : "attribute";
    d["type"] = e.type;
    d["unit"] = e.unit;
    d["defined"] = e.defined.file + ":" + std::to_string(e.defined.line);
    d["origin"] = e.origin;
    d["expression"] = e.expression;
    d["value"] = e.value;
    d["feeds"] = e.feeds;
    out.append(d);
  }
  return out;
}

py::dict doc_dict(const engine::BlockDoc& d, const engine::Registry& reg = registry()) {
  py::dict out;
  out["type"] = d.type;
  out["category"] = d.category;
  out["summary"] = d.summary;
  out["equation"] = d.equation;
  out["reference"] = d.reference;
  out["notes"] = d.notes;
  out["text"] = engine::format_datasheet(reg, d.type);  // the ports from the block's declaration
  py::list params;
  for (const engine::ParamDoc& p : d.params) {
    py::dict pd;
    pd["name"] = p.name;
    pd["type"] = p.type;
    pd["default"] = p.default_value;
    pd["unit"] = p.unit;
    pd["range"] = p.range;
    pd["description"] = p.description;
    params.append(pd);
  }
  out["params"] = params;
  return out;
}

// The message Model.set gives for a path the model does not have (the same suggestions).
std::string unknown_parameter(const PyModel& pm, const std::string& path) {
  try {
    engine::PathOverrides({{path, ""}}).check_all_used(pm.model.parameters(), pm.file);
  } catch (const engine::DiagramError& e) {
    if (!e.diagnostics().empty()) return python_terms(e.diagnostics().front().message);
    return python_terms(e.what());
  }
  return "unknown parameter '" + path + "'";
}

// --- The XML of a Builder, written with pugixml (which escapes every value) ---------------
//
// A node is (tag, [(attribute, value text)], [child nodes]); tags are the elements the loader
// reads, attribute names identifiers, values any text without control characters.
constexpr const char* kBuilderTags[] = {"diagram", "subsystem", "param", "block", "connect",
                                        "log", "inport", "outport"};

void write_node(pugi::xml_node parent, const py::handle& node, int depth) {
  if (depth > engine::kMaxNesting + 1)
    throw py::value_error("subsystems nested deeper than " + std::to_string(engine::kMaxNesting));
  const auto t = node.cast<py::tuple>();
  const std::string tag = t[0].cast<std::string>();
  if (std::none_of(std::begin(kBuilderTags), std::end(kBuilderTags),
                   [&](const char* k) { return tag == k; }))
    throw py::value_error("unknown element <" + tag + ">");
  pugi::xml_node e = parent.append_child(tag.c_str());
  for (auto a : t[1].cast<py::list>()) {
    const auto kv = a.cast<py::tuple>();
    const std::string name = kv[0].cast<std::string>();
    const std::string value = kv[1].cast<std::string>();
    if (!engine::is_identifier(name))
      throw py::value_error("attribute name '" + engine::text::clip(name) + "' of <" + tag +
                            "> is not an identifier (letters, digits and '_', not starting with a digit)");
    for (unsigned char c : value)
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r')
        throw py::value_error("attribute " + name + " of <" + tag +
                              "> contains a control character (code " + std::to_string(c) + ")");
    if (e.attribute(name.c_str()))
      throw py::value_error("attribute " + name + " of <" + tag + "> is given twice");
    e.append_attribute(name.c_str()).set_value(value.c_str());
  }
  for (auto c : t[2].cast<py::list>()) write_node(e, c, depth + 1);
}

std::string write_diagram(const py::tuple& root) {
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version").set_value("1.0");
  write_node(doc, root, 0);
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_indent, pugi::encoding_utf8);
  return out.str();
}

const engine::Registry::Entry& find_block(const std::string& type,
                                          const engine::Registry& reg = registry()) {
  const auto* e = reg.find(type);
  if (!e) {
    const auto near = reg.suggestions(type);
    throw py::key_error("unknown block type '" + type + "'" +
                        (near.empty() ? "" : " (" + engine::did_you_mean(near) + ")"));
  }
  return *e;
}

}  // namespace

// `_blocksim._lti`: engine/infra/lti.h for LinearModel's methods (python/blocksim/__init__.py).
// Matrices come in as float64 arrays; results go out as numpy arrays.
static void bind_lti(py::module_& mod) {
  using Eigen::MatrixXd;
  py::module_ lti = mod.def_submodule("_lti", "engine::lti (use LinearModel's methods)");
  // (values complex[n], damping[n], natural_frequency[n]), sorted as lti::poles sorts them.
  lti.def("poles", [](const MatrixXd& A, double h) {
    const auto ps = engine::lti::poles(A, h);
    py::array_t<std::complex<double>> v(static_cast<py::ssize_t>(ps.size()));
    py::array_t<double> z(static_cast<py::ssize_t>(ps.size())), w(static_cast<py::ssize_t>(ps.size()));
    auto vv = v.mutable_unchecked<1>();
    auto zz = z.mutable_unchecked<1>();
    auto ww = w.mutable_unchecked<1>();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      vv(i) = ps[i].value;
      zz(i) = ps[i].damping;
      ww(i) = ps[i].natural_frequency;
    }
    return py::make_tuple(v, z, w);
  }, py::arg("A"), py::arg("h") = 0.0);
  lti.def("zeros", [](const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D) {
    const auto zs = engine::lti::zeros(A, B, C, D);
    py::array_t<std::complex<double>> v(static_cast<py::ssize_t>(zs.size()));
    auto vv = v.mutable_unchecked<1>();
    for (std::size_t i = 0; i < zs.size(); ++i) vv(i) = zs[i];
    return v;
  });
  // complex[len(w), ny, nu]
  lti.def("freqresp", [](const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D,
                         const std::vector<double>& w, double h) {
    const auto G = engine::lti::freqresp(A, B, C, D, w, h);
    py::array_t<std::complex<double>> out({static_cast<py::ssize_t>(w.size()),
                                           static_cast<py::ssize_t>(C.rows()),
                                           static_cast<py::ssize_t>(B.cols())});
    auto o = out.mutable_unchecked<3>();
    for (std::size_t k = 0; k < G.size(); ++k)
      for (Eigen::Index i = 0; i < G[k].rows(); ++i)
        for (Eigen::Index j = 0; j < G[k].cols(); ++j) o(k, i, j) = G[k](i, j);
    return out;
  }, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("w"), py::arg("h") = 0.0);
  // float[len(t), ny, nu]
  lti.def("step", [](const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D,
                     const std::vector<double>& t, double h) {
    const auto Y = engine::lti::step(A, B, C, D, t, h);
    py::array_t<double> out({static_cast<py::ssize_t>(t.size()), static_cast<py::ssize_t>(C.rows()),
                             static_cast<py::ssize_t>(B.cols())});
    auto o = out.mutable_unchecked<3>();
    for (std::size_t k = 0; k < Y.size(); ++k)
      for (Eigen::Index i = 0; i < Y[k].rows(); ++i)
        for (Eigen::Index j = 0; j < Y[k].cols(); ++j) o(k, i, j) = Y[k](i, j);
    return out;
  }, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("t"), py::arg("h") = 0.0);
  // (gain[ny, nu], singular)
  lti.def("dcgain", [](const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, const MatrixXd& D,
                       double h) {
    const auto g = engine::lti::dcgain(A, B, C, D, h);
    return py::make_tuple(MatrixXd(g.gain), g.singular);
  }, py::arg("A"), py::arg("B"), py::arg("C"), py::arg("D"), py::arg("h") = 0.0);
}

PYBIND11_MODULE(_blocksim, mod) {
  mod.doc() = "blocksim engine bindings (use the blocksim package)";
  // The exceptions' docstrings are their help() and the Python API reference (docs/python.md);
  // python/tests/test_docstrings.py runs their examples.
  g_diagram_error = PyErr_NewExceptionWithDoc("blocksim.DiagramError", R"doc(A diagram that cannot be loaded, compiled or run as asked (a ValueError).

The message names the file and line (or the argument) and says what was expected and what
was found: an unknown block type or parameter path, a bad attribute value, a missing file::

    >>> blocksim.Builder("d").add("g", "Gian").load()
    Traceback (most recent call last):
    ...
    blocksim.DiagramError: ...unknown block type 'Gian'...
)doc", PyExc_ValueError, nullptr);
  g_simulation_error = PyErr_NewExceptionWithDoc("blocksim.SimulationError", R"doc(A run that stopped with an error (a RuntimeError): the solver failed, a signal became
NaN, a block raised.

The exception's ``result`` is the Result of the rows computed before the failure
(``completed`` False, ``error`` the message); Model.run(raise_on_error=False) returns that
Result instead of raising. x' = sqrt(c - t) is NaN from t = c::

    >>> b = blocksim.Builder("sq", t_end=2, solver="rk4", step=0.01, output_step=0.1)
    >>> b = b.param("c", 1)
    >>> b = b.add("clock", "Clock").add("f", "Fcn", inputs=1, expr="sqrt(c-u)")
    >>> b = b.add("x", "Integrator").connect("clock.out", "f.in").connect("f.out", "x.in")
    >>> try:
    ...     b.log("x.out", "x").load().run()
    ... except blocksim.SimulationError as e:
    ...     print(e.result.completed, e.result.rows > 0)
    False True
)doc", PyExc_RuntimeError, nullptr);
  mod.attr("DiagramError") = py::handle(g_diagram_error);
  mod.attr("SimulationError") = py::handle(g_simulation_error);
  g_metric_error = PyErr_NewExceptionWithDoc("blocksim.MetricError", R"doc(A metric that cannot be parsed or evaluated (a ValueError), located in its text::

    >>> blocksim.Metric("max(x,,)")
    Traceback (most recent call last):
    ...
    blocksim.MetricError: metric "max(x,,)" at character 7: expected an expression, found ','
)doc", PyExc_ValueError, nullptr);
  g_sweep_error = PyErr_NewExceptionWithDoc("blocksim.SweepError", R"doc(A sweep that cannot run as given (a ValueError): an empty grid, axes of different
lengths with zip=True, a metric named like a column of the table::

    >>> blocksim.sweep("demo/van_der_pol.xml", {"mu": [1, 2], "x1.x0": [1, 2, 3]}, zip=True)
    Traceback (most recent call last):
    ...
    blocksim.SweepError: zip=True pairs the axes value by value, so they need the same length: ...
)doc", PyExc_ValueError, nullptr);
  mod.attr("MetricError") = py::handle(g_metric_error);
  mod.attr("SweepError") = py::handle(g_sweep_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::DiagramError& e) {
      PyErr_SetString(g_diagram_error, python_terms(e.what()).c_str());
    } catch (const engine::SimulationError& e) {
      PyErr_SetString(g_simulation_error, python_terms(e.what()).c_str());
    } catch (const engine::MetricError& e) {
      PyErr_SetString(g_metric_error, python_terms(e.what()).c_str());
    } catch (const blocksim::SweepError& e) {
      PyErr_SetString(g_sweep_error, python_terms(e.what()).c_str());
    }
  });
  mod.attr("__version__") = engine::blocksim_version();
  mod.attr("source_commit") = engine::blocksim_source_commit();
  mod.attr("has_mat") = engine::mat_supported();
  bind_lti(mod);

  py::class_<RunOutput, ResultPtr>(mod, "Result")
      .def_property_readonly("completed", [](const RunOutput& r) { return r.result.completed; })
      .def_property_readonly("interrupted", [](const RunOutput& r) { return r.result.interrupted; })
      .def_property_readonly("t_reached", [](const RunOutput& r) { return r.result.t_reached; })
      .def_property_readonly("error", [](const RunOutput& r) -> py::object {
        if (!r.result.error) return py::none();
        return py::str(python_terms(r.result.error->what()));
      })
      .def_property_readonly("columns", [](const RunOutput& r) { return r.result.log.columns; })
      .def_property_readonly("rows", [](const RunOutput& r) { return r.result.log.rows(); })
      .def_property_readonly("run_name", [](const RunOutput& r) { return r.run_name; })
      .def_property_readonly("json", [](const RunOutput& r) { return r.json; })
      .def_property_readonly("stats", [](const RunOutput& r) { return stats_dict(r.result); })
      .def_property_readonly("t", [](const py::object& self) { return result_getitem(self, "t"); })
      .def("__getitem__", &result_getitem)
      .def("__contains__", [](const RunOutput& r, const std::string& n) {
        return r.result.log.find(n) >= 0 || r.result.log.find(n + "[1]") >= 0;
      })
      .def("data", [](const py::object& self) {  // the whole log, rows x columns, a view
        auto& r = *self.cast<ResultPtr>();
        return column_view(self, 0, r.result.log.cols());
      })
      .def("to_csv", [](const RunOutput& r, const std::string& path) {
        engine::write_file_atomic(path, engine::csv_text(r.result.log));
      })
      .def("to_json", [](const RunOutput& r, const std::string& path) {
        engine::write_file_atomic(path, r.json);
      })
      .def("to_mat", [](const RunOutput& r, const std::string& path) {
        if (!engine::mat_supported())
          throw std::runtime_error(path + ": this blocksim was built without matio (Debian: libmatio-dev)");
        engine::write_mat(path, *r.compiled, r.result.log, r.record);
      });
  // blocksim.animate (python/animate.cpp) reads a Result's log and the diagram it ran.
  pyanim::bind(mod, [](const py::handle& result) {
    const RunOutput& r = *result.cast<ResultPtr>();
    return pyanim::RunView{&r.result.log, r.compiled->source};
  });

  py::class_<PyModel>(mod, "Model")
      .def_static("load", [](const std::string& path, const std::vector<std::string>& include_paths,
                             const std::vector<std::string>& plugins) {
        blocksim::Options o;
        o.include_paths = include_paths;
        o.plugins = plugins;
        return PyModel{blocksim::Model::load(path, o), path};
      }, py::arg("path"), py::arg("include_paths") = std::vector<std::string>{},
         py::arg("plugins") = std::vector<std::string>{})
      .def_property_readonly("file", [](const PyModel& m) { return m.file; })
      .def_property_readonly("include_paths", [](const PyModel& m) {
        return m.model.options().include_paths;
      })
      .def_property_readonly("plugins", [](const PyModel& m) { return m.model.options().plugins; })
      .def("unknown_parameter", &unknown_parameter)
      .def_property_readonly("name", [](const PyModel& m) { return m.model.compiled()->name; })
      .def("describe", [](const PyModel& m) { return m.model.compiled()->describe(); })
      .def("set", [](PyModel& m, const py::handle& path, const py::handle& v) {
        m.model.set(text_of(path, "Model.set(path=...)"), expression_of(v, "Model.set(value=...)"));
      })
      .def("set_many", [](PyModel& m, const py::object& changes) {
        m.model.set(sets_of(changes, "Model.set"));
      })
      .def("param_entries", &param_entries)
      .def("overrides", [](const PyModel& m) { return m.model.overrides(); })
      .def("last_recompiled", [](const PyModel& m) { return m.model.last_recompiled(); })
      .def("run", &run_model, py::arg("settings") = py::dict(), py::arg("set") = py::none(),
           py::arg("raise_on_error") = true, py::arg("logs") = Pairs{},
           py::arg("log_states") = std::vector<std::string>{},
           py::arg("max_output") = engine::kDefaultMaxOutputBytes)
      // A, B, C, D and the names (engine/analysis/linearize.h): numpy arrays (rows x columns)
      // up to kDenseLimit states + inputs + outputs, scipy.sparse.csc_matrix above
      .def("linearize", [](const PyModel& m, const std::vector<std::string>& inputs,
                           const std::vector<std::string>& outputs, double at,
                           const py::dict& settings, double sample_time) {
        const engine::LinearModel lm = m.model.linearize(
            inputs, outputs, at, settings_of(settings, "Model.linearize"), sample_time);
        constexpr std::size_t kDenseLimit = 1000;
        const std::size_t size =
            lm.state_names.size() + lm.input_names.size() + lm.output_names.size();
        py::object csc = py::none();  // scipy.sparse.csc_matrix above the limit
        if (size > kDenseLimit) {
          try {
            csc = py::module_::import("scipy.sparse").attr("csc_matrix");
          } catch (const py::error_already_set&) {
            throw py::import_error(
                "Model.linearize: this model has " + std::to_string(size) +
                " states, inputs and outputs (more than " + std::to_string(kDenseLimit) +
                "), so A, B, C and D are returned as scipy.sparse matrices, but scipy cannot "
                "be imported; install it (pip install scipy)");
          }
        }
        const auto array = [&](const Eigen::SparseMatrix<double>& S) -> py::object {
          const auto rows = static_cast<py::ssize_t>(S.rows());
          const auto cols = static_cast<py::ssize_t>(S.cols());
          if (csc.is_none()) {
            py::array_t<double> a({rows, cols});
            auto v = a.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < rows; ++i)
              for (py::ssize_t j = 0; j < cols; ++j) v(i, j) = 0.0;
            for (int j = 0; j < S.outerSize(); ++j)
              for (Eigen::SparseMatrix<double>::InnerIterator it(S, j); it; ++it)
                v(it.row(), it.col()) += it.value();
            return py::object(std::move(a));
          }
          Eigen::SparseMatrix<double> M = S;
          M.makeCompressed();
          const auto nnz = static_cast<py::ssize_t>(M.nonZeros());
          py::array_t<double> data(nnz, M.valuePtr());
          py::array_t<int> indices(nnz, M.innerIndexPtr());
          py::array_t<int> indptr(cols + 1, M.outerIndexPtr());
          return csc(py::make_tuple(data, indices, indptr), py::arg("shape") = py::make_tuple(rows, cols));
        };
        py::dict d;
        d["A"] = array(lm.A);
        d["B"] = array(lm.B);
        d["C"] = array(lm.C);
        d["D"] = array(lm.D);
        d["state_names"] = lm.state_names;
        d["input_names"] = lm.input_names;
        d["output_names"] = lm.output_names;
        d["t"] = lm.t;
        d["sample_time"] = lm.sample_time;
        d["error_estimate"] = lm.error_estimate;
        d["warnings"] = lm.warnings;
        return d;
      }, py::arg("inputs"), py::arg("outputs"), py::arg("at") = 0.0,
         py::arg("settings") = py::dict(), py::arg("sample_time") = 0.0);

  py::class_<engine::Metric>(mod, "Metric")
      .def(py::init(&engine::Metric::parse), py::arg("text"))
      .def_property_readonly("text", &engine::Metric::text)
      .def_property_readonly("columns", &engine::Metric::columns)
      .def("evaluate", [](const engine::Metric& m, const RunOutput& r) {
        return m.evaluate(r.result.log);
      })
      .def("__repr__", [](const engine::Metric& m) { return "<blocksim.Metric " + m.text() + ">"; });

  py::class_<PySweep>(mod, "Sweep")
      .def(py::init(&make_sweep), py::arg("file"), py::arg("axes"), py::arg("zip") = false,
           py::arg("set") = py::none(), py::arg("settings") = py::dict(),
           py::arg("metrics") = py::list(),
           py::arg("max_output") = engine::kDefaultMaxOutputBytes)
      .def_property_readonly("size", [](const PySweep& s) { return s.grid.size(); })
      .def_property_readonly("paths", [](const PySweep& s) { return s.grid.paths(); })
      .def_property_readonly("metric_names", [](const PySweep& s) {
        std::vector<std::string> out;
        for (const auto& m : s.sweep.metrics) out.push_back(m.name);
        return out;
      })
      .def_property_readonly("sets", [](const PySweep& s) { return s.sweep.sets; })
      .def("point", [](const PySweep& s, long i) {
        if (i < 0 || i >= s.grid.size()) throw py::index_error("no point " + std::to_string(i));
        return s.grid.point(i);
      })
      .def("prepare", [](const PySweep& s, const std::vector<std::string>& include_paths,
                         const std::vector<std::string>& plugins) {
        blocksim::Options o;
        o.include_paths = include_paths;
        o.plugins = plugins;
        return PyModel{blocksim::prepare_base(s.sweep, o), s.sweep.file};
      }, py::arg("include_paths") = std::vector<std::string>{},
         py::arg("plugins") = std::vector<std::string>{},
      "Load and compile the file once, set the fixed values, check the paths and metrics")
      .def("run", &sweep_points, py::arg("base"), py::arg("indices") = py::none(),
           py::arg("jobs") = 1, py::arg("keep_runs") = false);

  mod.def("blocks", [](const std::vector<std::string>& plugins) {
    const auto reg = registry_with(plugins);
    py::list out;
    for (const auto& t : reg->types()) out.append(doc_dict(reg->find(t)->doc, *reg));
    return out;
  }, py::arg("plugins") = std::vector<std::string>{});
  mod.def("doc", [](const std::string& type, const std::vector<std::string>& plugins) {
    const auto reg = registry_with(plugins);
    return doc_dict(find_block(type, *reg).doc, *reg);
  }, py::arg("type"), py::arg("plugins") = std::vector<std::string>{});
  mod.def("_write_diagram", &write_diagram, py::arg("root"),
          "The XML text of (tag, [(attribute, value)], [children]) nodes, escaped by pugixml");
  mod.def("is_identifier", [](const std::string& s) { return engine::is_identifier(s); });
  // An operating point (engine/analysis/trim.h), for Model.trim: fixes as (target, value)
  // with a value a number, a list of numbers or expression text.
  mod.def("_trim", [](const PyModel& m, const std::vector<std::string>& inputs,
                      const std::vector<std::string>& outputs,
                      const std::vector<std::pair<std::string, py::object>>& fix_states,
                      const std::vector<std::pair<std::string, py::object>>& fix_inputs,
                      const std::vector<std::pair<std::string, py::object>>& fix_outputs,
                      double tolerance, const py::dict& settings) {
    const auto fixes = [](const std::vector<std::pair<std::string, py::object>>& in,
                          const std::string& where) {
      std::vector<engine::TrimFix> out;
      for (const auto& [target, v] : in) {
        engine::TrimFix f;
        f.target = target;
        f.option = "Model.trim(" + where + "=...) '" + target + "'";
        try {
          if (py::isinstance<py::str>(v))
            f.values = engine::parse_trim_value(f.option, v.cast<std::string>());
          else if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v))
            f.values = {v.cast<double>()};
          else
            f.values = v.cast<std::vector<double>>();
        } catch (const py::cast_error&) {
          throw py::type_error(f.option + ": expected a number, a list of numbers or text");
        } catch (const std::invalid_argument& e) {
          throw py::value_error(e.what());
        }
        if (f.values.empty()) throw py::value_error(f.option + ": no value");
        out.push_back(std::move(f));
      }
      return out;
    };
    engine::TrimRequest q;
    q.inputs = inputs;
    q.outputs = outputs;
    q.fix_states = fixes(fix_states, "fix_states");
    q.fix_inputs = fixes(fix_inputs, "fix_inputs");
    q.fix_outputs = fixes(fix_outputs, "fix_outputs");
    q.tolerance = tolerance;
    const engine::TrimResult r = engine::trim(
        m.model.compiled(),
        engine::resolve_settings(m.model.diagram().settings, settings_of(settings, "Model.trim"),
                                 m.model.file()),
        q);
    const auto named = [](const engine::NamedValues& nv, bool scalar_if_one) {
      py::dict d;
      for (const auto& [k, v] : nv) {
        if (scalar_if_one && v.size() == 1)
          d[py::str(k)] = v[0];
        else
          d[py::str(k)] = v;
      }
      return d;
    };
    py::dict d;
    d["states"] = named(r.op.states, false);
    d["inputs"] = named(r.op.inputs, true);
    d["outputs"] = named(r.op.outputs, true);
    d["residual"] = r.op.residual;
    d["t"] = r.op.t;
    d["converged"] = r.op.converged;
    d["iterations"] = r.op.iterations;
    d["method"] = r.op.method;
    d["worst"] = r.worst;
    d["warnings"] = r.warnings;
    return d;
  }, py::arg("model"), py::arg("inputs"), py::arg("outputs"), py::arg("fix_states"),
     py::arg("fix_inputs"), py::arg("fix_outputs"), py::arg("tolerance"),
     py::arg("settings") = py::dict());
}
