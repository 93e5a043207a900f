#pragma once
/// Apply a parameter change to a compiled diagram without re-running compile().
///
/// reparameterize() (the fast path of blocksim::Model::set): the diagram's ParameterTable
/// knows, for every param and block attribute, the text in effect, the scope it is evaluated
/// in and the params it names (engine/loading/parameters.h). The change replaces one entry's text; the
/// entries it feeds, directly or through other params, are evaluated again in load order (the
/// dependency graph points only forward), every other value is kept; the blocks with a
/// re-evaluated attribute are made again by the registry from their attributes and swapped into
/// a copy of the compiled model, whose tables stay as they are. No file is read or parsed.
/// Linear in the number of dependents plus the size of the compiled tables (one copy).
/// The result is null, with `why`, when the change needs a new load: a path the table does not
/// have (e.g. an attribute the file does not write), a param that reaches a block type, a
/// subsystem file, a port address, a <log> or a run setting, a text that does not evaluate, or
/// a block whose interface or sizes change (`needs_compile`: the caller then compiles).
///
/// reinitialize(): `fresh` is the same file set loaded again with the new values. When each
/// fresh block has the qualified id, type and declared interface of the compiled one (port
/// names and declared shapes, feedthrough, states, discrete states, memory, zero crossings,
/// sample time), accepts the compiled port shapes (its infer_sizes reports no conflict) and
/// sizes its slots identically, the result is a copy of `compiled` whose tables (evaluation
/// order, offsets, rates, logs) are unchanged, with the fresh blocks swapped in and the initial
/// states, discrete states and memory taken from them. Otherwise a size or the structure
/// changed: the result is null and `why` says what differs; the caller compiles `fresh` anew.
///
/// Both only read `compiled` (and the Diagram and ParameterTable it shares): concurrent calls
/// on one compiled model from several threads are safe.

#include <memory>
#include <string>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/model/registry.h"

namespace engine {

struct ReinitReport {
  int blocks = 0;          ///< blocks swapped in
  int changed_blocks = 0;  ///< of which some attribute's resolved value changed
  std::string why;         ///< why not (null result): e.g. "block 'g' (Gain): output 'out' ..."
  // reparameterize() only:
  int evaluated = 0;                   ///< params and attributes evaluated again
  std::vector<std::string> block_ids;  ///< the blocks made again and swapped in (qualified ids)
  /// Null because a block's interface or sizes, or the structure (a param reaching a block
  /// type, a file, an address or a <log>) change: the caller compiles anew (reinitialize()
  /// would refuse, or not see an address change).
  bool needs_compile = false;
};

std::shared_ptr<const CompiledDiagram> reparameterize(const CompiledDiagram& compiled,
                                                      const Registry& registry,
                                                      const std::string& path,
                                                      const std::string& text,
                                                      ReinitReport* report = nullptr);

std::shared_ptr<const CompiledDiagram> reinitialize(const CompiledDiagram& compiled,
                                                    std::shared_ptr<const Diagram> fresh,
                                                    ReinitReport* report = nullptr);

}  // namespace engine
