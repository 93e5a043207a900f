#pragma once
// `blocksim linearize FILE --input ADDR... --output ADDR... [--at T] [--sample-time H] --out DIR`:
// writes DIR/<run name>.linear.json (engine/analysis/linearize.h). Exit status: 0 written, 1
// diagram error (an address that is not a signal, T outside the run, a sample time a discrete
// block does not run at, a failed evaluation), 2 usage.

#include <string>
#include <vector>

#include "blocksim/blocksim.h"
#include "cli/options.h"
#include "engine/analysis/linearize.h"

namespace cli {

int cmd_linearize(const Options& o);

/// The model around the point --at gives: a time T (Model::linearize) or an operating point
/// OP.json written by blocksim trim (its states, and its inputs added to their signals).
engine::LinearModel linearize_point(const blocksim::Model& m, const Options& o,
                                    const std::vector<std::string>& inputs,
                                    const std::vector<std::string>& outputs);

}  // namespace cli
