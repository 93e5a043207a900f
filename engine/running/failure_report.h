#pragma once
/// Failure reports of a run: which block, signal or state a failure is blamed on, and why.

#include <string>

#include "engine/compiling/compile.h"
#include "engine/infra/errors.h"
#include "engine/running/workspace.h"
#include "solvers/solver.h"

namespace engine {

/// The block whose continuous states include state i, -1 if none.
int block_of_state(const CompiledDiagram& cd, int i);

/// A non-finite derivative in xdot (num_x values) at t: remember the first one, its state and
/// block, in `run` (for the error message).
[[gnu::noinline, gnu::cold]] void note_nonfinite(const CompiledDiagram& cd, RunBuffers& run,
                                                 double t, const double* xdot);

/// The error of a run that failed at t (flag: the solver's, if it failed), blamed on, in this
/// order: the block with a non-finite derivative (run.nonfinite_block), the block computing when
/// it failed (run.current_block), the first block with a non-finite output in rs.signals, the
/// state with the largest weighted local error of `solver` (may be null).
SimulationError failure_report(const CompiledDiagram& cd, const RunState& rs,
                               const RunBuffers& run, const solvers::Solver* solver,
                               const std::string& flag, int flag_value, double t,
                               const std::string& detail);

}  // namespace engine
