#pragma once
// `--format mat|both`: the run as a MATLAB v5 .mat file (matio). v5 because scipy.io.loadmat
// and Octave read it directly (7.3 is HDF5 and needs h5py in Python); its 2 GB-per-variable
// limit is far above any run here. Contents:
//   t            column of output times
//   <signal>     one variable per logged signal: rows x elements (vector signals one column
//                per element); named by mat_variables() below ("pid.integral" -> pid_integral)
//   run          struct of the run record: the JSON record's scalar fields as text, plus
//                `json`, the whole record, and `variables`, a JSON object from each variable
//                name to the signal it holds ({"t": "t", "pid_integral": "pid.integral"})
// matio is linked only into the plugin blocksim_mat.so (engine/output/mat_plugin/mat_plugin.h),
// loaded on first use from the directory of the executable or module this code is linked into
// (the build tree; the Python package), or ../lib/blocksim/ from it (install tree).

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/compiling/compile.h"
#include "engine/running/simulation.h"

namespace engine {

/// True when this build has matio (the plugin was built).
bool mat_supported();

/// "" when .mat files can be written, else why not (the plugin files tried and dlerror()).
std::string mat_unavailable();

/// The MATLAB variable name of each logged signal, in order, as (variable, signal): every byte
/// that is not an ASCII letter, digit or '_' becomes '_', a name not starting with a letter
/// gets "s_" in front, a keyword ("end") a '_' after it, at most 63 characters; a name already
/// taken (`t`, `run`, an earlier signal's: "a.b" and "a_b") gets _2, _3, ...
std::vector<std::pair<std::string, std::string>> mat_variables(
    const std::vector<std::string>& signals);

/// A real double matrix read from a .mat file (column-major).
struct MatMatrix {
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
};

/// Why read_mat_matrix failed; `missing` when the file has no such variable (`variables` then
/// lists the ones it has).
struct MatReadError : std::runtime_error {
  MatReadError(const std::string& what, bool missing, std::vector<std::string> variables)
      : std::runtime_error(what), missing(missing), variables(std::move(variables)) {}
  bool missing;
  std::vector<std::string> variables;
};

/// The real double matrix `variable` of the .mat file `path`, read by the plugin (loaded on
/// first use, as for writing). Throws MatReadError: no such variable, not a real double matrix,
/// not a .mat file, or no plugin (why).
MatMatrix read_mat_matrix(const std::string& path, const std::string& variable);

/// Write `path` atomically; `record` = (field, text) pairs of the run struct. A failure throws
/// std::runtime_error naming the file, the variable and why (the system's or matio's words).
void write_mat(const std::string& path, const engine::CompiledDiagram& cd, const engine::Log& log,
               const std::vector<std::pair<std::string, std::string>>& record);

/// One variable of write_mat_variables(): a real double matrix (rows x cols, column-major
/// `data`) or, when `is_cell`, an n x 1 cell array of char row vectors (`texts`).
struct MatVariable {
  std::string name;  ///< a MATLAB identifier (letter first; letters, digits, '_'; <= 63)
  std::size_t rows = 0, cols = 0;
  std::vector<double> data;
  bool is_cell = false;
  std::vector<std::string> texts;
};

/// Write `path` atomically (a part file renamed when complete) holding `variables`, in order,
/// through the plugin (e.g. `blocksim linearize --format mat`: A, B, C, D, states, ...). A
/// failure throws std::runtime_error naming the file, the variable and why; nothing is left at
/// `path` or beside it.
void write_mat_variables(const std::string& path, const std::vector<MatVariable>& variables);

}  // namespace engine
