#pragma once
// `blocksim report [--out DIR] [--facts FILE]... [--report-file FILE] [--jobs N]`: the
// conformance report (report/report.h builds it). What it covers is read from the report file
// (default diagrams/report.json, relative to the current directory, the repository root;
// report/model.h): its documents and their folders of facts files and experiments. With
// --facts, only those facts files and the experiments they name are checked, and the report
// file (when there is one) gives only the page's title and introduction.
//
// Exit status: 0 when every fact passed and every experiment completed; 1 otherwise (the page
// is still written and says what failed) or when the report file or a facts file is malformed
// (no page).

#include "cli/options.h"

namespace cli {

int cmd_report(const Options& o);

}  // namespace cli
