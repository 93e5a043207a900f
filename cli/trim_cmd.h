#pragma once
// `blocksim trim FILE [--input ADDR...] [--fix-state ID=V] [--fix-input ADDR=V]
// [--fix-output ADDR=V] [--output ADDR...] --out DIR`: writes DIR/<run name>.op.json
// (engine/analysis/trim.h). Exit status: 0 written, 1 diagram error or no operating point
// found (the residual and the closest point printed, nothing written), 2 usage.

#include <string>

#include "cli/options.h"
#include "engine/analysis/trim.h"

namespace cli {

int cmd_trim(const Options& o);

/// An op.json written by `blocksim trim` (its states and inputs; `source` set to `path`), for
/// `run --initial` and `linearize --at`. Throws engine::DiagramError naming the file and the
/// key for anything else, engine::FileReadError when it cannot be read.
engine::OperatingPoint read_operating_point(const std::string& path);

}  // namespace cli
