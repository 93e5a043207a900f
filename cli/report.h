#pragma once
// `blocksim report [--out DIR] [--facts FILE]... [--jobs N]`: the conformance report (issue 12).
//
// Runs every experiment (each `blocksim run FILE --out DIR/runs --figures DIR/figures`, as a
// child process, N at a time), draws the block picture of every figure's diagram
// (`blocksim draw` into DIR/diagrams), evaluates every fact of the facts files (cli/facts.h)
// on the runs' CSVs, and writes DIR/index.html: a summary (facts checked, passed, failed;
// experiments run; wall time), then one section per thesis figure with the regenerated
// figure, the block picture, SPEC's description, the facts table and the errata and proposals
// that apply. Static HTML with relative links only (the folder can be moved or zipped), no
// script, no external resource.
//
// Default facts: diagrams/cobot/facts_*.json, then diagrams/arm/facts_*.json (relative to the
// current directory, the repository root); with them every diagrams/cobot/exp_*.xml and
// diagrams/arm/exp_*.xml is run, also those no fact names (their figures are listed under
// "Other figures"). With --facts, only the experiments those files name.
//
// Exit status: 0 when every fact passed and every experiment completed; 1 otherwise (the page
// is still written and says what failed) or when a facts file is malformed (no page).

#include "cli/options.h"

namespace cli {

int cmd_report(const Options& o);

}  // namespace cli
