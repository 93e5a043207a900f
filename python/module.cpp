// The compiled part of the Python module (`blocksim._blocksim`); python/blocksim/__init__.py
// wraps it. Logged columns are numpy views of the run's Log (row-major, so a column is a
// strided view); each array's base is the Result, which keeps the Log alive.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <atomic>
#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blocks/register_all.h"
#include "blocksim/blocksim.h"
#include "engine/output.h"
#include "engine/registry.h"
#include "engine/run_record.h"
#ifdef BLOCKSIM_HAVE_MATIO
#include "cli/mat_output.h"
#endif

namespace py = pybind11;

namespace {

PyObject* g_diagram_error = nullptr;
PyObject* g_simulation_error = nullptr;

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

std::vector<std::pair<std::string, std::string>> sets_of(const py::object& set) {
  std::vector<std::pair<std::string, std::string>> out;
  if (set.is_none()) return out;
  for (auto kv : set.cast<py::dict>())
    out.emplace_back(kv.first.cast<std::string>(), expression_of(kv.second));
  return out;
}

// Default run name as the CLI builds it (cli/main.cpp default_run_name).
std::string run_name_of(const std::string& file,
                        const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string name = std::filesystem::path(file).stem().string();
  std::string tail;
  for (const auto& [k, v] : sets) tail += "__" + k + "=" + v;
  for (char& c : tail)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '=' ||
          c == '+' || c == '-'))
      c = '_';
  if (tail.size() > 120) tail = tail.substr(0, 100) + "__" + std::to_string(std::hash<std::string>{}(tail));
  return name + tail;
}

struct PyModel {
  blocksim::Model model;
  std::string file;
};

py::object run_model(const PyModel& pm, std::optional<double> t_end, std::optional<std::string> solver,
                     std::optional<double> rtol, std::optional<double> atol,
                     std::optional<double> output_step, std::optional<double> max_step,
                     std::optional<double> step, const py::object& set, bool raise_on_error) {
  const auto extra = sets_of(set);
  blocksim::Model m = pm.model;  // shares the compiled model; set() below swaps in a new one
  for (const auto& [k, v] : extra) m.set(k, v);
  engine::SimSettings s;
  s.t_end = t_end;
  s.solver = solver;
  s.rtol = rtol;
  s.atol = atol;
  s.output_step = output_step;
  s.max_step = max_step;
  s.step = step;
  const engine::RunSettings rs = engine::resolve_settings(m.diagram().settings, s, pm.file);

  auto out = std::make_shared<RunOutput>();
  out->compiled = m.compiled();
  auto all_sets = m.overrides();
  out->run_name = run_name_of(pm.file, all_sets);
  const std::string start_time = engine::utc_now_iso8601();

  std::atomic<bool> stop{false};
  PyObject *etype = nullptr, *evalue = nullptr, *etb = nullptr;
  {
    engine::Simulation sim(out->compiled, rs);
    sim.set_stop_flag(&stop);
    // Ctrl-C: Python's C handler only sets a flag; poll it with the GIL taken back briefly.
    sim.set_progress([&](double, double) {
      if (stop.load()) return;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        PyErr_Fetch(&etype, &evalue, &etb);
        stop.store(true);
      }
    });
    py::gil_scoped_release release;
    out->result = sim.run();
  }

  // The record, as `blocksim run` writes it; argv is the equivalent command line.
  engine::RecordInfo info;
  info.run_name = out->run_name;
  info.start_time = start_time;
  info.argv = {"run", pm.file};
  for (const auto& [k, v] : all_sets) {
    info.argv.push_back("--set");
    info.argv.push_back(k + "=" + v);
  }
  auto flag = [&](const char* name, const std::optional<double>& v) {
    if (v) {
      info.argv.push_back(name);
      info.argv.push_back(engine::format_double(*v));
    }
  };
  flag("--t-end", t_end);
  if (solver) {
    info.argv.push_back("--solver");
    info.argv.push_back(*solver);
  }
  flag("--rtol", rtol);
  flag("--atol", atol);
  flag("--output-step", output_step);
  flag("--max-step", max_step);
  flag("--step", step);
  info.overrides = all_sets;
  std::string cmdline = "blocksim";
  for (const auto& a : info.argv) cmdline += " " + a;
  const auto fields = engine::record_fields(m.diagram(), info);
  out->json = engine::metadata_json(*out->compiled, out->result, {{"command", cmdline}}, fields);
  std::string ov;
  for (const auto& [k, v] : all_sets) ov += (ov.empty() ? "" : "; ") + k + "=" + v;
  out->record = {{"diagram", out->compiled->file}, {"name", out->compiled->name},
                 {"run_name", out->run_name}, {"blocksim_version", engine::blocksim_version()},
                 {"source_commit", engine::blocksim_source_commit()}, {"start_time", start_time},
                 {"completed", out->result.completed ? "true" : "false"},
                 {"solver", rs.solver.method}, {"overrides", ov}, {"json", out->json}};

  py::object res = py::cast(out);
  if (etype) {  // interrupted from Python (KeyboardInterrupt): raise it with the partial result
    PyErr_NormalizeException(&etype, &evalue, &etb);
    if (evalue) PyObject_SetAttrString(evalue, "result", res.ptr());
    PyErr_Restore(etype, evalue, etb);
    throw py::error_already_set();
  }
  if (!out->result.completed && raise_on_error) {
    py::object exc = py::reinterpret_borrow<py::object>(g_simulation_error)(
        std::string(out->result.error->what()));
    exc.attr("result") = res;
    PyErr_SetObject(g_simulation_error, exc.ptr());
    throw py::error_already_set();
  }
  return res;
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
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::DiagramError& e) {
      PyErr_SetString(g_diagram_error, e.what());
    } catch (const engine::SimulationError& e) {
      PyErr_SetString(g_simulation_error, e.what());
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
      .def("run", &run_model, py::arg("t_end") = py::none(), py::arg("solver") = py::none(),
           py::arg("rtol") = py::none(), py::arg("atol") = py::none(),
           py::arg("output_step") = py::none(), py::arg("max_step") = py::none(),
           py::arg("step") = py::none(), py::arg("set") = py::none(),
           py::arg("raise_on_error") = true);

  mod.def("blocks", [] {
    py::list out;
    for (const auto& t : registry().types()) out.append(doc_dict(registry().find(t)->doc));
    return out;
  });
  mod.def("doc", [](const std::string& type) { return doc_dict(find_block(type).doc); });
}
