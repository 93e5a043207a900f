#pragma once
// The conformance report (`blocksim report`), built from its model (report/model.h).
//
// Runs every experiment (each `blocksim run FILE --out DIR/runs --figures DIR/figures`, as a
// child process, N at a time), draws the block picture of every figure's diagram
// (`blocksim draw` into DIR/diagrams), evaluates every fact of the facts files (report/facts.h)
// on the runs' CSVs, and writes DIR/index.html: a summary (facts checked, passed, failed;
// experiments run; wall time), then one section per figure with the regenerated figure, the
// block picture, the facts' source's description, the facts table and the errata and proposals
// that apply, and the interactive viewer of every animation the experiments declare
// (report/animations.h: DIR/animations/<run>/<id>.html, in an iframe beside the figures).
// Static HTML with relative links only (the folder can be moved or zipped), no external
// resource; the page itself has no script (the viewers are three.js pages).
//
// The facts files are the model's documents' (each document's folder), and with them every
// experiment of those folders is run, also those no fact names (their figures are listed under
// "Other figures"); given facts files instead (--facts), only the experiments those files name.
//
// Exit status: 0 when every fact passed and every experiment completed; 1 otherwise (the page
// is still written and says what failed). A malformed facts file, or an --out folder that holds
// something else, throws std::runtime_error before anything is run (no page).

#include <string>
#include <vector>

#include "report/model.h"

namespace report {

struct Settings {
  std::string out = "results/report";     ///< the report folder
  std::vector<std::string> facts;         ///< facts files instead of the model's documents'
  std::vector<std::string> include_paths; ///< passed on to every run and draw
  int jobs = 2;                           ///< children run at a time
  bool quiet = false;                     ///< no "report: N experiments ..." line
  std::string exe;                        ///< the blocksim binary the children execute
};

/// Build the report of `model` into `s.out`; returns the exit status.
int build_report(const Model& model, const Settings& s);

}  // namespace report
