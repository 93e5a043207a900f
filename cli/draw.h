#pragma once
// `blocksim draw`: a block picture of a diagram with Graphviz.

#include <optional>
#include <string>

#include "engine/compiling/compile.h"
#include "engine/model/diagram.h"

namespace cli {

/// Graphviz DOT of the hierarchical diagram `d` (compiled as `cd`, for the signal sizes):
/// every block a record with its named input ports on the left and output ports on the right;
/// every subsystem a cluster with its inports and outports as small nodes, or, nested deeper
/// than `depth` levels (0: the top level only), one record box with its ports; every
/// connection an edge labelled with the signal's name (the source port) and its size.
/// Blocks of type FreeInput (blocksim/free_inputs.h) are drawn as "free input" arrows.
std::string draw_dot(const engine::Diagram& d, const engine::CompiledDiagram& cd,
                     std::optional<int> depth);

/// Run Graphviz `dot` on `dot_text`, writing `out` in the format its extension names (svg, png,
/// pdf; ".dot" writes the text itself). Atomic: written as OUT.part, renamed on success. Throws
/// std::runtime_error when dot is missing ("install graphviz") or fails (its messages).
void render_dot(const std::string& dot_text, const std::string& out);

}  // namespace cli
