#pragma once
// The command line's options as the library's (blocksim/blocksim.h): every command that loads a
// diagram loads and compiles it through blocksim::Model, as Python and C++ programs do.

#include "blocksim/blocksim.h"
#include "cli/options.h"

namespace cli {

/// The library options of a command that loads a diagram: its --set, --log, --log-state,
/// --include-path, --plugin and --max-output, the <figure> elements kept; a command other than run binds
/// a subsystem file's inports to placeholders (check, graph, draw).
blocksim::Options model_options(const Options& o);

}  // namespace cli
