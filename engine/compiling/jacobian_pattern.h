#pragma once
/// Structural sparsity of the Jacobian df/dx of a compiled diagram, from its port graph.
///
/// Between major steps, state x_j of block B reaches the derivatives of block C when a path
/// leads from an output of B that is recomputed in minor evaluations (CompiledDiagram::
/// minor_order; held discrete and constant outputs are frozen there) along connections and
/// declared feedthrough (input -> output of a block, again minor outputs only) to an input of C.
/// Conservatively, every minor output of a block with states depends on all of its states, and
/// a block's derivatives on all of its states and inputs: the pattern is a superset of the
/// numeric non-zeros at block granularity. Cost: one breadth-first search per block with
/// states, each over the part of the graph it reaches (linear in the graph size for diagrams
/// whose feedthrough paths are local, as chains are); it stops early, returning false, once the
/// pattern would exceed `max_entries` (a nearly dense Jacobian is better served by the dense
/// solver).

#include <cstddef>
#include <vector>

#include "engine/compiling/compile.h"

namespace engine {

/// Compressed-column pattern: rows of column j are rows[colptr[j] .. colptr[j + 1]), sorted.
/// Returns false (and leaves both empty) when it would hold more than max_entries entries.
bool jacobian_pattern(const CompiledDiagram& cd, std::vector<int>& colptr, std::vector<int>& rows,
                      std::size_t max_entries);

}  // namespace engine
