#pragma once
// `blocksim sweep` and `blocksim sweep-merge` (docs/scripting.md, "Sweeps"; the library part is
// blocksim/sweep.h).
//
//   DIR/<run name>.csv, .json   each run's files, as `blocksim run` writes them
//   DIR/sweep.csv               index,run,<varied paths>,status,wall_s,<metrics>,message
//   DIR/sweep.json              what identifies the sweep (fingerprint, file, vary, metrics,
//                               points) for sweep-merge; with --shard K/N both are named
//                               sweep.shard-K-of-N.{csv,json}
//
// Exit status: 0 every run completed, 3 a run failed, could not run or its files could not be
// written (the manifest lists every point that finished), 2 usage or diagram error before any
// run (also: --out holds another sweep's manifest, whose runs this one would overwrite), 130
// interrupted by SIGINT or SIGTERM (the manifest lists the runs that finished).

#include <atomic>

#include "cli/options.h"

namespace cli {

int cmd_sweep(const Options& o, const std::atomic<bool>& stop);
int cmd_sweep_merge(const Options& o);

}  // namespace cli
