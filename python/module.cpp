// The compiled part of the Python module (`blocksim._blocksim`); python/blocksim/__init__.py
// wraps it. Logged columns are numpy views of the run's Log (row-major, so a column is a
// strided view); each array's base is the Result, which keeps the Log alive.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "blocks/register_all.h"
#include "blocksim/blocksim.h"
#include "blocksim/sweep.h"
#include "engine/metrics.h"
#include "engine/output.h"
#include "engine/registry.h"
#include "engine/run_record.h"
#include "engine/text.h"
#ifdef BLOCKSIM_HAVE_MATIO
#include "cli/mat_output.h"
#endif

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

// A value for set(): a number, a string (an expression) or a sequence of numbers (a vector).
std::string expression_of(const py::handle& v) {
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "1" : "0";
  if (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v))
    return engine::format_double(v.cast<double>());
  try {
    const auto xs = v.cast<std::vector<double>>();
    std::string t = "[";
    for (std::size_t i = 0; i < xs.size(); ++i) t += (i ? " " : "") + engine::format_double(xs[i]);
    return t + "]";
  } catch (const py::cast_error&) {
    throw py::type_error("a parameter value is a number, a string expression or a sequence of "
                         "numbers, got " + std::string(py::str(py::type::of(v))));
  }
}

using Pairs = std::vector<std::pair<std::string, std::string>>;

Pairs sets_of(const py::object& set) {
  Pairs out;
  if (set.is_none()) return out;
  for (auto kv : set.cast<py::dict>())
    out.emplace_back(kv.first.cast<std::string>(), expression_of(kv.second));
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

// Keyword arguments (None: the file's setting) as SimSettings; an unknown key is a TypeError.
engine::SimSettings settings_of(const py::dict& kw) {
  engine::SimSettings s;
  for (auto kv : kw) {
    const auto key = kv.first.cast<std::string>();
    const SettingField* f = nullptr;
    for (const auto& c : kSettingFields)
      if (key == c.key) f = &c;
    if (!f) {
      std::vector<std::string> known;
      for (const auto& c : kSettingFields) known.emplace_back(c.key);
      throw py::type_error("unknown run setting '" + key + "' (known: " + engine::text::list(known) + ")");
    }
    if (kv.second.is_none()) continue;
    if (f->number)
      s.*(f->number) = kv.second.cast<double>();
    else
      s.*(f->text) = kv.second.cast<std::string>();
  }
  return s;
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
                                  const engine::SimSettings& s) {
  std::vector<std::string> argv{"run", file};
  for (const auto& a : assignments(sets)) argv.insert(argv.end(), {"--set", a});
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
  info.argv = run_argv(file, sets, s);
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

// Runs `work` with the GIL released on a thread of its own while this (the calling) thread
// polls Python's signal handlers every 50 ms: Ctrl-C sets `stop` (the work stops early) and
// leaves the KeyboardInterrupt fetched in `*pending` (null when none). Any exception of the
// work is rethrown here once the GIL is back.
void run_interruptible(const std::function<void()>& work, std::atomic<bool>& stop,
                       PyObject* pending[3]) {
  std::mutex mu;
  std::condition_variable cv;
  bool finished = false;
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    std::thread runner([&] {
      try {
        work();
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mu);
      finished = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mu);
    while (!finished) {
      cv.wait_for(lock, std::chrono::milliseconds(50));
      if (finished || stop.load()) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {
          PyErr_Fetch(&pending[0], &pending[1], &pending[2]);
          stop.store(true);
        }
      }
      lock.lock();
    }
    lock.unlock();
    runner.join();
  }
  if (error) std::rethrow_exception(error);
}

// Raise the fetched KeyboardInterrupt with `attr` = `value` attached.
[[noreturn]] void raise_pending(PyObject* pending[3], const char* attr, const py::object& value) {
  PyErr_NormalizeException(&pending[0], &pending[1], &pending[2]);
  if (pending[1]) PyObject_SetAttrString(pending[1], attr, value.ptr());
  PyErr_Restore(pending[0], pending[1], pending[2]);
  throw py::error_already_set();
}

py::object run_model(const PyModel& pm, const py::dict& settings, const py::object& set,
                     bool raise_on_error, double max_output) {
  const engine::SimSettings s = settings_of(settings);
  blocksim::Model m = pm.model;  // shares the compiled model; set() below swaps in a new one
  for (const auto& [k, v] : sets_of(set)) m.set(k, v);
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
        std::string(r.error->what()));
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
  s.sets = sets_of(set);
  s.settings = settings_of(settings);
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
    for (auto v : pv[1]) {
      a.values.push_back(expression_of(v));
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
  run_interruptible(
      [&] {
        blocksim::run_points(base.model, ps.sweep, ps.grid, idx, jobs,
                             [&](blocksim::PointResult&& r) {
                               if (!keep) r.run.reset();
                               std::lock_guard<std::mutex> lock(mu);
                               done.push_back(std::move(r));
                             },
                             &stop);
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

py::dict doc_dict(const engine::BlockDoc& d) {
  py::dict out;
  out["type"] = d.type;
  out["category"] = d.category;
  out["summary"] = d.summary;
  out["equation"] = d.equation;
  out["reference"] = d.reference;
  out["notes"] = d.notes;
  out["text"] = engine::format_doc(d);
  return out;
}

const engine::Registry::Entry& find_block(const std::string& type) {
  const auto* e = registry().find(type);
  if (!e) {
    const auto near = registry().suggestions(type);
    throw py::key_error("unknown block type '" + type + "'" +
                        (near.empty() ? "" : " (" + engine::did_you_mean(near) + ")"));
  }
  return *e;
}

}  // namespace

PYBIND11_MODULE(_blocksim, mod) {
  mod.doc() = "blocksim engine bindings (use the blocksim package)";
  g_diagram_error = PyErr_NewException("blocksim.DiagramError", PyExc_ValueError, nullptr);
  g_simulation_error = PyErr_NewException("blocksim.SimulationError", PyExc_RuntimeError, nullptr);
  mod.attr("DiagramError") = py::handle(g_diagram_error);
  mod.attr("SimulationError") = py::handle(g_simulation_error);
  g_metric_error = PyErr_NewException("blocksim.MetricError", PyExc_ValueError, nullptr);
  g_sweep_error = PyErr_NewException("blocksim.SweepError", PyExc_ValueError, nullptr);
  mod.attr("MetricError") = py::handle(g_metric_error);
  mod.attr("SweepError") = py::handle(g_sweep_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::DiagramError& e) {
      PyErr_SetString(g_diagram_error, e.what());
    } catch (const engine::SimulationError& e) {
      PyErr_SetString(g_simulation_error, e.what());
    } catch (const engine::MetricError& e) {
      PyErr_SetString(g_metric_error, e.what());
    } catch (const blocksim::SweepError& e) {
      PyErr_SetString(g_sweep_error, e.what());
    }
  });
  mod.attr("__version__") = engine::blocksim_version();
  mod.attr("source_commit") = engine::blocksim_source_commit();
#ifdef BLOCKSIM_HAVE_MATIO
  mod.attr("has_mat") = true;
#else
  mod.attr("has_mat") = false;
#endif

  py::class_<RunOutput, ResultPtr>(mod, "Result")
      .def_property_readonly("completed", [](const RunOutput& r) { return r.result.completed; })
      .def_property_readonly("interrupted", [](const RunOutput& r) { return r.result.interrupted; })
      .def_property_readonly("t_reached", [](const RunOutput& r) { return r.result.t_reached; })
      .def_property_readonly("error", [](const RunOutput& r) -> py::object {
        if (!r.result.error) return py::none();
        return py::str(r.result.error->what());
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
#ifdef BLOCKSIM_HAVE_MATIO
        cli::write_mat(path, *r.compiled, r.result.log, r.record);
#else
        throw std::runtime_error(path + ": this blocksim was built without matio (Debian: libmatio-dev)");
#endif
      });

  py::class_<PyModel>(mod, "Model")
      .def_static("load", [](const std::string& path) {
        return PyModel{blocksim::Model::load(path), path};
      })
      .def_property_readonly("file", [](const PyModel& m) { return m.file; })
      .def_property_readonly("name", [](const PyModel& m) { return m.model.compiled()->name; })
      .def("describe", [](const PyModel& m) { return m.model.compiled()->describe(); })
      .def("set", [](PyModel& m, const std::string& path, const py::handle& v) {
        m.model.set(path, expression_of(v));
      })
      .def("param_entries", &param_entries)
      .def("overrides", [](const PyModel& m) { return m.model.overrides(); })
      .def("last_recompiled", [](const PyModel& m) { return m.model.last_recompiled(); })
      .def("run", &run_model, py::arg("settings") = py::dict(), py::arg("set") = py::none(),
           py::arg("raise_on_error") = true,
           py::arg("max_output") = engine::kDefaultMaxOutputBytes);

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
      .def("prepare", [](const PySweep& s) {
        return PyModel{blocksim::prepare_base(s.sweep), s.sweep.file};
      }, "Load and compile the file once, set the fixed values, check the paths and metrics")
      .def("run", &sweep_points, py::arg("base"), py::arg("indices") = py::none(),
           py::arg("jobs") = 1, py::arg("keep_runs") = false);

  mod.def("blocks", [] {
    py::list out;
    for (const auto& t : registry().types()) out.append(doc_dict(registry().find(t)->doc));
    return out;
  });
  mod.def("doc", [](const std::string& type) { return doc_dict(find_block(type).doc); });
}
