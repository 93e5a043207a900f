#pragma once
/// Re-initialise a compiled diagram after a parameter change, without re-running compile().
///
/// `fresh` is the same file set loaded again with the new parameter values (the loader
/// re-evaluates every attribute and builds every block anew from its attributes). When each
/// fresh block has the qualified id, type and declared interface of the compiled one (port
/// names and declared shapes, feedthrough, states, discrete states, memory, zero crossings,
/// sample time), accepts the compiled port shapes (its infer_sizes reports no conflict) and
/// sizes its slots identically, the result is a copy of `compiled` whose tables (evaluation
/// order, offsets, rates, logs) are unchanged, with the fresh blocks swapped in and the initial
/// states, discrete states and memory taken from them. Otherwise a size or the structure
/// changed: the result is null and `why` says what differs; the caller compiles `fresh` anew.

#include <memory>
#include <string>

#include "engine/compile.h"

namespace engine {

struct ReinitReport {
  int blocks = 0;          ///< blocks swapped in
  int changed_blocks = 0;  ///< of which some attribute's resolved value changed
  std::string why;         ///< why not (null result): e.g. "block 'g' (Gain): output 'out' ..."
};

std::shared_ptr<const CompiledDiagram> reinitialize(const CompiledDiagram& compiled,
                                                    std::shared_ptr<const Diagram> fresh,
                                                    ReinitReport* report = nullptr);

}  // namespace engine
