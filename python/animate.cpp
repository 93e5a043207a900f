// blocksim.animate (python/animate.h): which <animation> of the diagram, the keyword overrides,
// resolve() against the Result's columns, and the drawing on a thread of its own.
#include "python/animate.h"
#include "python/interruptible.h"

#include <pybind11/stl.h>

#include <Python.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "anim/animation_spec.h"
#include "anim/html.h"
#include "anim/render.h"
#include "engine/infra/suggest.h"
#include "engine/infra/text.h"
#include "engine/output/output.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace pyanim {

namespace {

using engine::text::quote;

// Keyword overrides as (attribute, text); nullopt removes the attribute (back to its default).
using Attributes = std::vector<std::pair<std::string, std::optional<std::string>>>;

// One animation of one Result, resolved; the Result object keeps the log and diagram alive.
struct PyAnimation {
  py::object result;
  RunView run;
  anim::ResolvedAnimation resolved;
  long long frames = 0;
};

// Runs `work` on a thread of its own with the GIL released, while this thread checks Python's
// signal handlers every 50 ms: Ctrl-C sets the flag `work` is given (anim::render stops between
// frames) and, once `work` has returned, raises KeyboardInterrupt here. Otherwise an exception
// of `work` is rethrown here.
void interruptible(const std::function<void(const std::atomic<bool>& stop)>& work) {
  std::atomic<bool> stop{false};
  PyObject* pending[3] = {nullptr, nullptr, nullptr};
  std::exception_ptr error;
  try {
    pyinterrupt::run([&] { work(stop); }, stop, pending);
  } catch (...) {
    error = std::current_exception();
  }
  if (pending[0]) {
    PyErr_Restore(pending[0], pending[1], pending[2]);
    throw py::error_already_set();
  }
  if (error) std::rethrow_exception(error);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  if (from.empty()) return s;
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// "blocksim.animate(kind='cobot', l=..., fps=...)": where an animation given in Python is.
std::string call_text(const std::optional<std::string>& kind, const Attributes& attrs) {
  std::string s = "blocksim.animate(";
  bool first = true;
  if (kind) s += "kind=" + quote(*kind), first = false;
  for (const auto& a : attrs) s += (first ? "" : ", ") + a.first + "=...", first = false;
  return s + ")";
}

PyAnimation make_animation(const py::object& result, const RunSource& source,
                           const std::optional<std::string>& kind,
                           const std::optional<std::string>& id, const Attributes& attrs) {
  PyAnimation out;
  out.result = result;
  out.run = source(result);
  const engine::Diagram& d = *out.run.diagram;
  const engine::Log& log = *out.run.log;
  if (kind && *kind != "cobot" && *kind != "arm")
    throw py::value_error("blocksim.animate(kind=...): expected \"cobot\" or \"arm\", got " +
                          quote(*kind));

  const std::vector<anim::AnimationSpec> specs = anim::parse_animations(d);
  std::vector<std::string> ids;
  for (const auto& s : specs) ids.push_back(s.id);
  const std::string file = d.file().empty() ? std::string("the diagram") : d.file();
  const anim::AnimationSpec* pick = nullptr;
  if (id) {
    for (const auto& s : specs)
      if (s.id == *id) pick = &s;
    if (!pick) {
      std::string msg = "blocksim.animate(id=" + quote(*id) + "): " + file;
      if (specs.empty()) {
        msg += " declares no <animation>";
      } else {
        msg += " declares no <animation id=" + quote(*id) + ">";
        const auto near = engine::closest_names(*id, ids, 3);
        msg += near.empty() ? "; declared: " + engine::text::list(ids)
                            : "; " + engine::did_you_mean(near);
      }
      throw py::value_error(msg);
    }
    if (kind && pick->kind != *kind)
      throw py::value_error("blocksim.animate(id=" + quote(*id) + ", kind=" + quote(*kind) +
                            "): " + pick->loc.str() + ": animation " + quote(*id) + " is a " +
                            pick->kind + " animation");
  } else if (kind) {
    for (const auto& s : specs)
      if (s.kind == *kind && !pick) pick = &s;
  } else {
    if (specs.empty())
      throw py::value_error("blocksim.animate: " + file +
                            " declares no <animation>: give the kind, "
                            "blocksim.animate(result, kind=\"cobot\") or kind=\"arm\"");
    pick = &specs.front();
  }

  // The element as declared (or a new one of the kind), with the keyword overrides applied.
  engine::ExtraElement e;
  if (pick) {
    for (const auto& x : d.extras)
      if (x.tag == "animation" && x.get("id") == pick->id) {
        e = x;
        break;
      }
    if (!attrs.empty()) e.loc = {pick->loc.str() + " with " + call_text(std::nullopt, attrs), 0, 0};
  } else {
    e.tag = "animation";
    e.attributes = {{"id", *kind}, {"kind", *kind}};
    e.loc = {call_text(kind, attrs), 0, 0};
  }
  for (const auto& [name, value] : attrs) {
    auto it = std::find_if(e.attributes.begin(), e.attributes.end(),
                           [&](const auto& a) { return a.first == name; });
    if (!value) {
      if (it != e.attributes.end()) e.attributes.erase(it);
    } else if (it != e.attributes.end()) {
      it->second = *value;
    } else {
      e.attributes.emplace_back(name, *value);
    }
  }
  const anim::AnimationSpec spec = anim::parse_animation(e);
  out.resolved = anim::resolve(spec, log.columns, &d);
  const long long rows = log.kept() ? log.rows() : 0;
  if (rows == 0)
    throw py::value_error("blocksim.animate: animation " + quote(spec.id) +
                          ": the run kept no rows, there is nothing to draw");
  // The size of anim::frame_times(t0, t1, fps, speed), by its formula: a count far too large to
  // draw is reported, not allocated.
  const double n = std::floor((log.at(rows - 1, 0) - log.at(0, 0)) / (spec.speed / spec.fps) + 1e-9);
  out.frames = n >= 0 && n < 9e18 ? static_cast<long long>(n) + 1 : 1;
  return out;
}

// The standalone page (three.js inside it) of the animation.
std::string page(const PyAnimation& a) {
  std::string html;
  const anim::ResolvedAnimation& resolved = a.resolved;
  const engine::Log& log = *a.run.log;
  interruptible([&](const std::atomic<bool>& stop) {
    const anim::Animation scene = anim::build_animation(resolved, log);
    if (stop.load()) throw anim::Interrupted("animation '" + resolved.spec.id + "' interrupted");
    html = anim::standalone_viewer_html(scene);
  });
  return html;
}

// Draws the animation to `path` through a temporary name beside it (with the same extension,
// the format): renamed on success, removed when the drawing failed or was interrupted, so
// `path` is either the whole new file or as it was.
void save(const PyAnimation& a, const std::string& path) {
  const fs::path target(path);
  anim::output_format(target);  // a bad extension fails before anything is drawn
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code dir_ec;
  if (!fs::is_directory(dir, dir_ec))
    throw std::runtime_error("cannot write '" + path + "': there is no directory '" +
                             dir.string() + "'");
  const std::string part = engine::part_path(path) + target.extension().string();
  const anim::ResolvedAnimation& resolved = a.resolved;
  const engine::Log& log = *a.run.log;
  interruptible([&](const std::atomic<bool>& stop) {
    const auto drop = [&] {
      std::error_code ec;
      fs::remove(part, ec);
    };
    anim::RenderOptions options;
    options.stop = &stop;
    try {
      anim::render(resolved, log, part, options);
    } catch (const anim::Interrupted&) {
      drop();
      throw;
    } catch (const std::invalid_argument& e) {
      drop();
      throw std::invalid_argument(replace_all(e.what(), part, path));
    } catch (const std::exception& e) {
      drop();
      throw std::runtime_error(replace_all(e.what(), part, path));
    }
    if (stop.load()) {
      drop();
      throw anim::Interrupted("animation '" + resolved.spec.id + "' interrupted");
    }
    std::error_code ec;
    fs::rename(part, target, ec);
    if (ec) {
      drop();
      throw std::runtime_error("cannot write '" + path + "': " + ec.message());
    }
  });
}

}  // namespace

void bind(py::module_& mod, RunSource source) {
  py::class_<PyAnimation>(mod, "_Animation")
      .def_property_readonly("id", [](const PyAnimation& a) { return a.resolved.spec.id; })
      .def_property_readonly("kind", [](const PyAnimation& a) { return a.resolved.spec.kind; })
      .def_property_readonly("fps", [](const PyAnimation& a) { return a.resolved.spec.fps; })
      .def_property_readonly("speed", [](const PyAnimation& a) { return a.resolved.spec.speed; })
      .def_property_readonly("trail", [](const PyAnimation& a) { return a.resolved.spec.trail; })
      .def_property_readonly("size", [](const PyAnimation& a) {
        return std::make_pair(a.resolved.spec.width, a.resolved.spec.height);
      })
      .def_property_readonly("frames", [](const PyAnimation& a) { return a.frames; })
      .def("html", &page, "The standalone viewer page (three.js inside it)")
      .def("save", &save, py::arg("path"),
           "Draw to path (.mp4, .gif or .html), through a temporary name renamed on success");
  mod.def("_animation",
          [source](const py::object& result, const std::optional<std::string>& kind,
                   const std::optional<std::string>& id, const Attributes& attrs) {
            return make_animation(result, source, kind, id, attrs);
          },
          py::arg("result"), py::arg("kind") = py::none(), py::arg("id") = py::none(),
          py::arg("attributes") = Attributes{},
          "The animation of a Result: declared in its diagram (id, else the first of kind, "
          "else the first) or of the kind with the defaults, with attributes overridden");
}

}  // namespace pyanim
