#pragma once
/// Run settings: the diagram's attributes merged with the command line's overrides, checked.

#include <string>

#include "engine/model/diagram.h"
#include "engine/infra/errors.h"
#include "solvers/solver.h"

namespace engine {

/// Fully resolved run settings (diagram attributes overridden by the command line).
struct RunSettings {
  double t_end = 0.0;        ///< s
  double output_step = 0.0;  ///< s
  solvers::SolverSettings solver;
  /// Run every output through its block's calc function instead of the execution plan's
  /// kernels (the same code: for tests and benchmarks of the plan).
  bool generic_calc = false;
  /// A major step without a hit or event at the point where the zero-crossing functions were
  /// just evaluated reuses those outputs instead of computing them again (false: always
  /// compute; for tests of the reuse).
  bool reuse_root_outputs = true;
  /// Where the settings were written (the <diagram> element), for time-grid and size errors;
  /// just the file when unknown.
  SourceLoc loc;
};

/// Merge the diagram's settings with overrides (CLI); throws DiagramError naming what is
/// missing or invalid ("no rtol given: set rtol=\"...\" on <diagram> or pass --rtol").
RunSettings resolve_settings(const SimSettings& diagram, const SimSettings& overrides,
                             const std::string& where);

}  // namespace engine
