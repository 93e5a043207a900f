#pragma once
// `blocksim linearize FILE --input ADDR... --output ADDR... [--at T] [--sample-time H] --out DIR`:
// writes DIR/<run name>.linear.json (engine/analysis/linearize.h). Exit status: 0 written, 1
// diagram error (an address that is not a signal, T outside the run, a sample time a discrete
// block does not run at, a failed evaluation), 2 usage.

#include "cli/options.h"

namespace cli {

int cmd_linearize(const Options& o);

}  // namespace cli
