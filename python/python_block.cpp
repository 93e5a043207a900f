// The block type "python": a block whose behaviour is a Python class derived from
// blocksim.PythonBlock (python/blocksim/_pyblock.py reads and checks the class's declaration).
//
// Registered with the built-in types of the process that imports the Python module, so only
// the Python module's loader knows it. What the block holds after its constructor is
// immutable: the class's declaration, the instance made at load, its bound methods and the
// read-only parameter mapping. Everything a run writes lives in the engine (states, discrete
// states, outputs) or in the block's scratch (one per workspace: the dict `u` of numpy arrays,
// the state array `x`, the buffer of the outputs of one outputs() call), so one compiled model
// runs in any number of simulations at once.
//
// The GIL is taken around each Python call only (runs release it). Per call the C++ side copies
// the inputs and the state into the scratch's preallocated arrays and allocates nothing itself;
// what Python allocates is the float t, the method's own objects and the values it returns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Python.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/discrete/sample_period.h"
#include "engine/infra/errors.h"
#include "engine/infra/text.h"
#include "engine/loading/attributes.h"
#include "engine/model/block.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace py = pybind11;

namespace pyblock {

namespace {

// Python objects held by a block or a scratch: dropped with the GIL held (a block or a
// workspace may be destroyed on a thread that does not hold it); at interpreter exit left alone.
struct Objects {
  std::vector<py::object> items;
  py::object& add(py::object o) {
    items.push_back(std::move(o));
    return items.back();
  }
  ~Objects() {
    if (!Py_IsInitialized()) {
      for (auto& o : items) o.release();
      return;
    }
    py::gil_scoped_acquire gil;
    items.clear();
  }
};

// The GIL for one Python call. A thread the engine runs on (a run's thread, a sweep's worker)
// has no Python thread state of its own: taking the GIL there would make one and delete it
// again on every call (most of a call's cost). The first call on such a thread makes one that
// lives until the thread ends.
class Gil {
 public:
  Gil() {
    if (!kept_.made) kept_.make();
  }

 private:
  struct Kept {
    bool made = false;
    bool own = false;
    void make() {
      made = true;
      if (PyGILState_GetThisThreadState() != nullptr) return;  // a Python thread: it has one
      py::gil_scoped_acquire gil;
      gil.inc_ref();  // outlives `gil`: pybind11 finds it again in its thread-local slot
      own = true;
    }
    ~Kept() {
      if (!own || !Py_IsInitialized() || _Py_IsFinalizing()) return;
      py::gil_scoped_acquire gil;
      gil.dec_ref();  // `gil`'s own release then deletes the thread state
    }
  };
  static thread_local Kept kept_;  // interpreter plumbing of the thread, no run state
  py::gil_scoped_acquire gil_;
};
thread_local Gil::Kept Gil::kept_;

py::module_ helpers() { return py::module_::import("blocksim._pyblock"); }

std::string shape_text(int rows, int cols) {
  return cols == 1 ? std::to_string(rows) : std::to_string(rows) + "x" + std::to_string(cols);
}

std::string num(double v) { return engine::format_double(v); }

}  // namespace

class PythonBlock final : public engine::Block {
 public:
  PythonBlock(const std::string& id, engine::Attributes& p);
  ~PythonBlock() override;

  void calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const override;
  void update_discrete(const engine::Eval& ev, engine::VectorRef xd) const override;
  void calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const override;
  bool update_major(const engine::Eval& ev, engine::MajorStep& m) const override;
  bool updates_at_major_steps() const override { return has_reset_; }
  std::unique_ptr<engine::BlockScratch> make_scratch() const override;

 private:
  struct Port {
    std::string name;
    int rows = 1, cols = 1;
    int offset = 0;  // outputs: into the scratch's buffer of all outputs
    int size() const { return rows * cols; }
  };
  struct Scratch;
  struct Computed {};  // the cache's value: the outputs are in the scratch

  void calc_output(const engine::Eval& ev, engine::VectorRef y, int k) const;
  void calc_all_outputs(const engine::Eval& ev, Computed&) const;
  // Calls method `fn` (named `what`) with (t, x, u, p[, extra]) after copying the inputs and
  // the state into the scratch; x's discrete part from `xd` when given. GIL held by the caller.
  py::object call(const engine::Eval& ev, Scratch& s, PyObject* fn, const char* what,
                  const double* xd = nullptr, PyObject* extra = nullptr) const;
  // The Python error just raised by `what`, as an exception whose message has the traceback.
  [[noreturn]] void python_failed(const char* what) const;
  // `v` as rows x cols doubles (column-major) into `out`, checked: a number for one element,
  // else a sequence or numpy array of that shape, every element finite.
  void read_values(PyObject* v, double* out, int rows, int cols, const std::string& what) const;

  std::string class_name_;
  std::vector<Port> ins_, outs_;
  std::vector<engine::InputPort> in_;
  int nc_ = 0, nd_ = 0, nz_ = 0, ny_ = 0;
  bool has_reset_ = false;
  engine::StateSlot x_;
  engine::DiscreteSlot xd_;
  engine::ZeroCrossingSlot zc_;
  engine::ModeSlot handled_;  // the time of the last event on_zero_crossing was called at
  engine::CacheSlot<Computed> all_outputs_;
  // Borrowed from objects_ (which keeps them alive): the callables and the parameters.
  PyObject* outputs_fn_ = nullptr;
  PyObject* derivatives_fn_ = nullptr;
  PyObject* update_fn_ = nullptr;
  PyObject* zero_crossings_fn_ = nullptr;
  PyObject* reset_fn_ = nullptr;
  PyObject* params_ = nullptr;
  std::vector<PyObject*> out_keys_;  // the output names as Python strings
  std::vector<std::string> out_names_;
  std::unique_ptr<Objects> objects_;
};

struct PythonBlock::Scratch final : engine::BlockScratch {
  Objects objects;
  PyObject* u = nullptr;  // dict: input name -> read-only numpy array
  PyObject* x = nullptr;  // read-only numpy array, continuous then discrete states
  std::vector<double*> u_data;
  double* x_data = nullptr;
  std::vector<double> y;      // the outputs of the last outputs() call, concatenated
  std::vector<double> reset;  // on_zero_crossing's new state
};

PythonBlock::PythonBlock(const std::string& id, engine::Attributes& p)
    : Block(id, "python"), objects_(std::make_unique<Objects>()) {
  const std::string spec = p.require<std::string>("class");
  py::gil_scoped_acquire gil;
  py::dict d;
  try {
    d = helpers().attr("declaration")(spec);
  } catch (py::error_already_set& e) {
    if (e.matches(PyExc_ValueError) || e.matches(PyExc_TypeError)) {
      // "class Name: ..." is about the class's declaration; anything else about finding it.
      const std::string msg = py::str(e.value()).cast<std::string>();
      throw engine::ParameterError(msg.rfind("class ", 0) == 0 ? "" : "class", msg);
    }
    throw engine::ParameterError("class", "'" + spec + "': " + e.what());
  }
  class_name_ = d["name"].cast<std::string>();

  // Parameters: the class's defaults, each overridden by the block's attribute of that name
  // (an expression over the diagram's params, as for every block).
  py::dict values;
  for (auto item : d["params"].cast<py::list>()) {
    const auto t = item.cast<py::tuple>();
    const std::string name = t[0].cast<std::string>(), kind = t[1].cast<std::string>();
    if (kind == "double") {
      values[name.c_str()] = p.get<double>(name, t[2].cast<double>());
    } else if (kind == "string") {
      values[name.c_str()] = p.get<std::string>(name, t[2].cast<std::string>());
    } else if (kind == "vector") {
      const auto def = t[2].cast<std::vector<double>>();
      const Eigen::VectorXd v = p.get<Eigen::VectorXd>(
          name, Eigen::Map<const Eigen::VectorXd>(def.data(), static_cast<Eigen::Index>(def.size())));
      values[name.c_str()] = std::vector<double>(v.data(), v.data() + v.size());
    } else {
      const auto rows = t[2].cast<std::vector<std::vector<double>>>();
      Eigen::MatrixXd def(static_cast<Eigen::Index>(rows.size()),
                          static_cast<Eigen::Index>(rows.empty() ? 0 : rows[0].size()));
      for (Eigen::Index r = 0; r < def.rows(); ++r)
        for (Eigen::Index c = 0; c < def.cols(); ++c) def(r, c) = rows[r].at(c);
      const Eigen::MatrixXd m = p.get<Eigen::MatrixXd>(name, def);
      py::list out;
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        py::list row;
        for (Eigen::Index c = 0; c < m.cols(); ++c) row.append(m(r, c));
        out.append(row);
      }
      values[name.c_str()] = out;
    }
  }
  for (auto item : values) {  // every parameter finite, as every block checks its numbers
    const std::string name = item.first.cast<std::string>();
    if (py::isinstance<py::str>(item.second)) continue;
    const py::array_t<double> a = py::array_t<double>::ensure(item.second);
    for (py::ssize_t k = 0; k < a.size(); ++k)
      if (!std::isfinite(a.data()[k]))
        throw engine::ParameterError(name, "expected finite values, got " + num(a.data()[k]));
  }
  params_ = objects_->add(helpers().attr("read_only")(values)).ptr();

  // Ports.
  const auto ports = [](const py::handle& list) {
    std::vector<Port> out;
    for (auto item : list.cast<py::list>()) {
      const auto t = item.cast<py::tuple>();
      out.push_back({t[0].cast<std::string>(), t[1].cast<int>(), t[2].cast<int>(), 0});
    }
    return out;
  };
  ins_ = ports(d["inputs"]);
  outs_ = ports(d["outputs"]);
  for (const Port& port : ins_)
    in_.push_back(declare_input(port.name, engine::Shape::matrix(port.rows, port.cols)));
  std::vector<engine::InputPort> through;
  const bool all = d["feedthrough"].is_none();
  if (!all)
    for (auto name : d["feedthrough"].cast<py::list>())
      through.push_back(in_[input_index(name.cast<std::string>())]);
  const auto feedthrough = [&] {
    return all ? engine::Feedthrough::all() : engine::Feedthrough(through);
  };
  all_outputs_ = declare_cache("outputs()", &PythonBlock::calc_all_outputs, feedthrough());
  for (std::size_t k = 0; k < outs_.size(); ++k) {
    outs_[k].offset = ny_;
    ny_ += outs_[k].size();
    const int index = static_cast<int>(k);
    add_output(outs_[k].name, engine::Shape::matrix(outs_[k].rows, outs_[k].cols),
               [index](const engine::Block& b, const engine::Eval& ev, engine::VectorRef y) {
                 static_cast<const PythonBlock&>(b).calc_output(ev, y, index);
               },
               feedthrough(), "");
    out_keys_.push_back(objects_->add(py::str(outs_[k].name)).ptr());
    out_names_.push_back(outs_[k].name);
  }

  // States: x0 from a parameter or a value, a single number broadcast.
  nc_ = d["nc"].cast<int>();
  nd_ = d["nd"].cast<int>();
  const auto x0spec = d["x0"].cast<py::tuple>();
  std::vector<double> x0;
  std::string x0_name = "initial_state";
  if (x0spec[0].cast<std::string>() == "param") {
    x0_name = x0spec[1].cast<std::string>();
    py::object v = values[x0_name.c_str()];
    if (py::isinstance<py::str>(v))
      throw engine::ParameterError(x0_name, "initial_state '" + x0_name +
                                                "' is a string; expected numbers");
    x0 = py::array_t<double>::ensure(v).attr("ravel")().cast<std::vector<double>>();
  } else {
    x0 = x0spec[1].cast<std::vector<double>>();
  }
  const int nx = nc_ + nd_;
  if (x0.size() == 1 && nx != 1) x0.assign(nx, x0[0]);
  if (nx > 0 && static_cast<int>(x0.size()) != nx)
    throw engine::ParameterError(
        x0_name, "expected " + std::to_string(nx) + " initial values (" + std::to_string(nc_) +
                     " continuous + " + std::to_string(nd_) + " discrete states), got " +
                     std::to_string(x0.size()));
  for (double v : x0)
    if (!std::isfinite(v))
      throw engine::ParameterError(x0_name, "expected finite initial values, got " + num(v));
  if (nc_ > 0)
    x_ = declare_state("x", Eigen::Map<const Eigen::VectorXd>(x0.data(), nc_));
  if (nd_ > 0)
    xd_ = declare_discrete_state("xd", Eigen::Map<const Eigen::VectorXd>(x0.data() + nc_, nd_));

  // Sample time of update(): a value or a parameter.
  if (!d["sample_time"].is_none()) {
    const auto st = d["sample_time"].cast<py::tuple>();
    double period = 0.0;
    std::string where = "sample_time";
    if (st[0].cast<std::string>() == "param") {
      where = st[1].cast<std::string>();
      py::object v = values[where.c_str()];
      if (!py::isinstance<py::float_>(v))
        throw engine::ParameterError(where, "sample_time '" + where + "' must be a number");
      period = v.cast<double>();
    } else {
      period = st[1].cast<double>();
    }
    if (nd_ == 0)
      throw engine::ParameterError("class", "class " + class_name_ +
                                                ": sample_time is for update(): declare "
                                                "discrete_states > 0, or drop sample_time");
    try {
      set_sample_time(blocks::checked_sample_time(period, st[2].cast<double>()));
    } catch (const engine::ParameterError& e) {
      throw engine::ParameterError(where, std::string(e.what()));
    }
  }

  nz_ = d["nz"].cast<int>();
  if (nz_ > 0) zc_ = declare_zero_crossing("g", engine::SizeRule::fixed(nz_));
  has_reset_ = d["has_reset"].cast<bool>();
  if (has_reset_)
    handled_ = declare_mode("event time", engine::SizeRule::fixed(1),
                            -std::numeric_limits<double>::infinity());
  if (has_reset_ && nx == 0)
    throw engine::ParameterError("class", "class " + class_name_ +
                                              ": on_zero_crossing returns a new state, but the "
                                              "block has no states");

  py::object instance = objects_->add(d["instance"]);
  const auto method = [&](const char* name, bool wanted) -> PyObject* {
    if (!wanted) return nullptr;
    return objects_->add(instance.attr(name)).ptr();
  };
  outputs_fn_ = method("outputs", !outs_.empty());
  derivatives_fn_ = method("derivatives", nc_ > 0);
  update_fn_ = method("update", nd_ > 0);
  zero_crossings_fn_ = method("zero_crossings", nz_ > 0);
  reset_fn_ = method("on_zero_crossing", has_reset_);
}

PythonBlock::~PythonBlock() = default;

std::unique_ptr<engine::BlockScratch> PythonBlock::make_scratch() const {
  Gil gil;
  auto s = std::make_unique<Scratch>();
  py::dict u;
  for (const Port& port : ins_) {
    py::array_t<double, py::array::f_style> a =
        port.cols == 1 ? py::array_t<double, py::array::f_style>(port.rows)
                       : py::array_t<double, py::array::f_style>({port.rows, port.cols});
    s->u_data.push_back(a.mutable_data());
    std::fill_n(s->u_data.back(), port.size(), 0.0);
    a.attr("setflags")(py::arg("write") = false);
    u[port.name.c_str()] = a;
  }
  s->u = s->objects.add(u).ptr();
  py::array_t<double> x(nc_ + nd_);
  s->x_data = x.mutable_data();
  std::fill_n(s->x_data, nc_ + nd_, 0.0);
  x.attr("setflags")(py::arg("write") = false);
  s->x = s->objects.add(x).ptr();
  s->y.assign(ny_, 0.0);
  s->reset.assign(nc_ + nd_, 0.0);
  return s;
}

[[noreturn]] void PythonBlock::python_failed(const char* what) const {
  py::error_already_set e;  // takes the error indicator
  std::string tb;
  try {
    tb = helpers().attr("format_exception")(e.value(), e.trace()).cast<std::string>();
  } catch (py::error_already_set& again) {
    tb = e.what();
  }
  throw std::runtime_error(class_name_ + "." + what + "() raised " + tb);
}

py::object PythonBlock::call(const engine::Eval& ev, Scratch& s, PyObject* fn, const char* what,
                             const double* xd, PyObject* extra) const {
  for (std::size_t i = 0; i < in_.size(); ++i) {
    const auto u = ev.input(in_[i]);
    std::memcpy(s.u_data[i], u.data(), sizeof(double) * static_cast<std::size_t>(u.size()));
  }
  if (nc_ > 0) {
    const auto x = ev.state(x_);
    std::memcpy(s.x_data, x.data(), sizeof(double) * static_cast<std::size_t>(nc_));
  }
  if (nd_ > 0) {
    if (!xd) xd = ev.discrete_state(xd_).data();
    std::memcpy(s.x_data + nc_, xd, sizeof(double) * static_cast<std::size_t>(nd_));
  }
  PyObject* t = PyFloat_FromDouble(ev.t());
  if (!t) python_failed(what);
  PyObject* args[5] = {t, s.x, s.u, params_, extra};
  PyObject* r = PyObject_Vectorcall(fn, args, extra ? 5 : 4, nullptr);
  Py_DECREF(t);
  if (!r) python_failed(what);
  return py::reinterpret_steal<py::object>(r);
}

void PythonBlock::read_values(PyObject* v, double* out, int rows, int cols,
                              const std::string& what) const {
  const int n = rows * cols;
  const std::string expected = n == 1 ? "a number" : shape_text(rows, cols) + " values";
  if (n == 1 && (PyFloat_Check(v) || PyLong_Check(v))) {
    out[0] = PyFloat_AsDouble(v);
    if (out[0] == -1.0 && PyErr_Occurred()) python_failed(what.c_str());
  } else {
    py::object a = py::reinterpret_borrow<py::object>(v);
    auto arr = py::array_t<double, py::array::f_style | py::array::forcecast>::ensure(a);
    if (!arr)
      throw std::runtime_error(what + ": expected " + expected + ", got " +
                               py::str(py::type::of(a).attr("__name__")).cast<std::string>());
    bool ok = arr.size() == n;
    if (ok && arr.ndim() == 2) ok = arr.shape(0) == rows && arr.shape(1) == cols;
    if (ok && arr.ndim() > 2) ok = false;
    if (ok && arr.ndim() == 1 && cols != 1) ok = false;  // a matrix is returned as a matrix
    if (!ok) {
      std::string got;
      for (py::ssize_t k = 0; k < arr.ndim(); ++k) {
        if (k) got += 'x';
        got += std::to_string(arr.shape(k));
      }
      throw std::runtime_error(what + ": expected " + expected + ", got " +
                               (arr.ndim() == 0 ? std::string("a number") : got + " values"));
    }
    std::memcpy(out, arr.data(), sizeof(double) * static_cast<std::size_t>(n));
  }
  for (int k = 0; k < n; ++k)
    if (!std::isfinite(out[k]))
      throw std::runtime_error(what + ": element " + std::to_string(k + 1) + " is " +
                               num(out[k]) + " (expected finite values)");
}

void PythonBlock::calc_all_outputs(const engine::Eval& ev, Computed&) const {
  Scratch& s = ev.scratch<Scratch>();
  Gil gil;
  const py::object r = call(ev, s, outputs_fn_, "outputs");
  PyObject* d = r.ptr();
  const std::vector<std::string>& names = out_names_;
  if (!PyDict_Check(d))
    throw std::runtime_error(class_name_ + ".outputs() returned " +
                             py::str(py::type::of(r).attr("__name__")).cast<std::string>() +
                             "; expected a dict {output name: value} (outputs: " +
                             engine::text::list(names) + ")");
  for (std::size_t k = 0; k < outs_.size(); ++k) {
    PyObject* v = PyDict_GetItemWithError(d, out_keys_[k]);
    if (!v) {
      if (PyErr_Occurred()) python_failed("outputs");
      throw std::runtime_error(class_name_ + ".outputs() returned no value for output '" +
                               outs_[k].name + "' (outputs: " + engine::text::list(names) + ")");
    }
    read_values(v, s.y.data() + outs_[k].offset, outs_[k].rows, outs_[k].cols,
                class_name_ + ".outputs()['" + outs_[k].name + "']");
  }
  if (PyDict_Size(d) != static_cast<Py_ssize_t>(outs_.size())) {
    PyObject *key, *value;
    Py_ssize_t pos = 0;
    while (PyDict_Next(d, &pos, &key, &value)) {
      const std::string k = py::str(key).cast<std::string>();
      if (std::find(names.begin(), names.end(), k) != names.end()) continue;
      std::string msg = class_name_ + ".outputs() returned '" + k + "', which is not an output (outputs: " +
                        engine::text::list(names) + ")";
      const py::object close =
          py::module_::import("difflib").attr("get_close_matches")(k, names, 1);
      if (py::len(close)) msg += "; did you mean '" + close[py::int_(0)].cast<std::string>() + "'?";
      throw std::runtime_error(msg);
    }
  }
}

void PythonBlock::calc_output(const engine::Eval& ev, engine::VectorRef y, int k) const {
  ev.cache(all_outputs_);
  const Scratch& s = ev.scratch<Scratch>();
  std::memcpy(y.data(), s.y.data() + outs_[k].offset,
              sizeof(double) * static_cast<std::size_t>(outs_[k].size()));
}

void PythonBlock::calc_derivatives(const engine::Eval& ev, engine::VectorRef xdot) const {
  if (nc_ == 0) return;
  Scratch& s = ev.scratch<Scratch>();
  Gil gil;
  const py::object r = call(ev, s, derivatives_fn_, "derivatives");
  read_values(r.ptr(), xdot.data(), nc_, 1, class_name_ + ".derivatives()");
}

void PythonBlock::update_discrete(const engine::Eval& ev, engine::VectorRef xd) const {
  if (nd_ == 0) return;
  Scratch& s = ev.scratch<Scratch>();
  Gil gil;
  const py::object r = call(ev, s, update_fn_, "update", xd.data());
  read_values(r.ptr(), xd.data(), nd_, 1, class_name_ + ".update()");
}

void PythonBlock::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  if (nz_ == 0) return;
  Scratch& s = ev.scratch<Scratch>();
  Gil gil;
  const py::object r = call(ev, s, zero_crossings_fn_, "zero_crossings");
  read_values(r.ptr(), g.data(), nz_, 1, class_name_ + ".zero_crossings()");
}

bool PythonBlock::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  if (!has_reset_) return false;
  bool fired = false;
  for (int j = 0; j < nz_; ++j) fired = fired || ev.zero_crossing_fired(zc_, j) != 0;
  // Once per event: the engine calls update_major again until nothing changes, with the same
  // crossings fired.
  if (!fired || ev.memory(handled_)[0] == ev.t()) return false;
  m.memory(handled_)[0] = ev.t();
  Scratch& s = ev.scratch<Scratch>();
  Gil gil;
  py::tuple directions(nz_);
  for (int j = 0; j < nz_; ++j) directions[j] = ev.zero_crossing_fired(zc_, j);
  const py::object r = call(ev, s, reset_fn_, "on_zero_crossing", nullptr, directions.ptr());
  if (r.is_none()) return false;
  read_values(r.ptr(), s.reset.data(), nc_ + nd_, 1, class_name_ + ".on_zero_crossing()");
  bool changed = false;
  for (int k = 0; k < nc_; ++k)
    if (s.reset[k] != s.x_data[k]) {
      m.reset_state(x_, k, s.reset[k]);
      changed = true;
    }
  for (int k = 0; k < nd_; ++k)
    if (s.reset[nc_ + k] != s.x_data[nc_ + k]) {
      m.reset_discrete(xd_, k, s.reset[nc_ + k]);
      changed = true;
    }
  return changed;
}

namespace {

const engine::BlockRegistration kPythonRegistration{
    {.type = "python",
     .category = "python",
     .summary = "A block written in Python: a subclass of blocksim.PythonBlock",
     .ports = {{"(the class's input_ports)", "in", "as declared", "-", "u[name]"},
               {"(the class's output_ports)", "out", "as declared", "-",
                "outputs(t, x, u, p)[name]"}},
     .params = {{"class", "string", "", "-",
                 "module:Class, imported when the diagram is loaded; every other attribute "
                 "sets one of the class's parameters",
                 "blocksim._pyblock:ExampleGain"}},
     .equation = "y = outputs(t, x, u, p); dx/dt = derivatives(t, x, u, p); "
                 "x[k+1] = update(t, x, u, p)",
     .reference = "",
     .notes = "Only when the diagram is loaded from Python (blocksim.load). Ports, parameters, "
              "states, feedthrough and sample time are the class's attributes; "
              "blocksim.doc(Class) gives its datasheet."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      return std::make_unique<PythonBlock>(id, p);
    }};

}  // namespace

}  // namespace pyblock
