#pragma once
// `--format mat|both`: the run as a MATLAB v5 .mat file (matio). v5 because scipy.io.loadmat
// and Octave read it directly (7.3 is HDF5 and needs h5py in Python); its 2 GB-per-variable
// limit is far above any run here. Contents:
//   t            column of output times
//   <signal>     one variable per logged signal: rows x elements (vector signals one column
//                per element); names are the log names with every character that is not a
//                letter, digit or '_' replaced by '_' ("pid.integral" -> pid_integral)
//   run          struct of the run record: the JSON record's scalar fields as text, plus
//                `json`, the whole record
// matio is linked only into the plugin blocksim_mat.so (cli/mat/mat_plugin.h), loaded on first
// use from next to the executable (build tree), or ../lib/blocksim/ from it (install tree).

#include <string>
#include <utility>
#include <vector>

#include "engine/compile.h"
#include "engine/simulation.h"

namespace cli {

/// True when this build has matio (the plugin was built).
bool mat_supported();

/// "" when .mat files can be written, else why not (the plugin files tried and dlerror()).
std::string mat_unavailable();

/// Write `path` atomically; `record` = (field, text) pairs of the run struct.
void write_mat(const std::string& path, const engine::CompiledDiagram& cd, const engine::Log& log,
               const std::vector<std::pair<std::string, std::string>>& record);

}  // namespace cli
