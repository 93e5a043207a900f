#pragma once
/// The solvers' own check of the system they are given (solvers/solver.cpp).

#include <span>
#include <string>

#include "solvers/solver.h"

namespace solvers {

/// What every solver's initialize() checks first: throws std::invalid_argument, each message
/// starting "solver '<solver>': ", when `system` cannot be integrated from `x0`: no state when
/// `needs_a_state` (CVODE; the fixed-step methods take none), a negative count, no rhs,
/// num_roots > 0 without roots, or x0 not of num_states values.
void check_system(const std::string& solver, const OdeSystem& system,
                  std::span<const double> x0, bool needs_a_state);

}  // namespace solvers
