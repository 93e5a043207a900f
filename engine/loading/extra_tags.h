#pragma once
// The elements of an experiment file that the engine loads but does not use (LoadOptions::
// extra_tags, engine/loading/xml_loader.h): kept verbatim in Diagram::extras for the floors above.

#include <set>
#include <string>

namespace engine {

/// <figure> (plot/figure.h) and <animation> (anim/animation_spec.h). Every loader of experiment
/// files passes these: blocksim::Model (so the CLI and the Python module), and the tests and
/// benches that load the shipped diagrams with engine::load_diagram.
inline const std::set<std::string> kDiagramExtraTags = {"figure", "animation"};

}  // namespace engine
