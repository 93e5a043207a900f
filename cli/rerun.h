#pragma once
// `blocksim rerun RUN.json [--force] [--out DIR] [--figures DIR] [--run-name NAME] [--quiet]`:
// the run a record describes (engine/output/run_record.h), again.
//
// Before anything runs it checks the record: every file it lists must still have its SHA-256
// (else it refuses, unless --force), and the diagram its argv runs must be its "diagram", one of
// those files. The run happens from the record's "cwd", with the record's "include_paths" as
// --include-path values (BLOCKSIM_PATH is not read: the record says where the includes were
// found). --out, --figures and --run-name replace the recorded values in the argv of the run,
// so the new record says where it wrote; with --out and no --figures, a run that drew figures
// draws them into <--out DIR>/figures: a rerun with --out writes nothing at the recorded paths.
// Any other option of run (--set, --t-end, ...) is a usage error: it is not the recorded run.

#include "cli/options.h"

namespace cli {

/// `run` is the run command (cli/main.cpp), given the Options of the rewritten argv.
int cmd_rerun(const Options& o, int (*run)(const Options&));

}  // namespace cli
