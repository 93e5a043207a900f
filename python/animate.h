#pragma once
// blocksim.animate and blocksim.Animation (python/blocksim/__init__.py): the compiled part.
// An animation of a Result is resolved (anim/animation_spec.h) against the Result's columns and
// the diagram it ran, then drawn by anim::render (a file) or anim::standalone_viewer_html (a
// page for a notebook), with the GIL released and Ctrl-C stopping the drawing.
#include <pybind11/pybind11.h>

#include <functional>
#include <memory>

#include "engine/model/diagram.h"
#include "engine/running/row_writer.h"

namespace pyanim {

// What an animation reads of a Result: its log (kept in memory) and the diagram it ran.
struct RunView {
  const engine::Log* log = nullptr;
  std::shared_ptr<const engine::Diagram> diagram;
};

// The RunView of a `_blocksim.Result` object (module.cpp knows its type).
using RunSource = std::function<RunView(const pybind11::handle& result)>;

// Defines `_animation(result, kind, id, attributes)` and the class `_Animation` in `mod`.
void bind(pybind11::module_& mod, RunSource source);

}  // namespace pyanim
