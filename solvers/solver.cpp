#include "solvers/solver.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/cvode_solver.h"
#include "solvers/rk4_solver.h"
#include "solvers/system_check.h"

namespace solvers {

namespace {
constexpr SolverInfo kSolvers[] = {
    {"cvode-bdf", SolverInfo::Kind::kAdaptive,
     "CVODE, variable-order BDF with Newton iteration (stiff systems)"},
    {"cvode-adams", SolverInfo::Kind::kAdaptive,
     "CVODE, variable-order Adams-Moulton with Newton iteration (non-stiff systems)"},
    {"rk4", SolverInfo::Kind::kFixedStep, "classical fourth-order Runge-Kutta, fixed step"},
    {"euler", SolverInfo::Kind::kFixedStep, "forward Euler, fixed step"},
};
}  // namespace

void check_system(const std::string& solver, const OdeSystem& system,
                  std::span<const double> x0, bool needs_a_state) {
  const std::string who = "solver '" + solver + "': ";
  if (needs_a_state) {
    if (system.num_states <= 0)
      throw std::invalid_argument(who + "needs at least one state, got num_states = " +
                                  std::to_string(system.num_states));
    if (system.num_roots < 0)
      throw std::invalid_argument(who + "num_roots must be >= 0, got " +
                                  std::to_string(system.num_roots));
  } else if (system.num_states < 0 || system.num_roots < 0) {
    throw std::invalid_argument(who + "num_states and num_roots must be >= 0, got " +
                                std::to_string(system.num_states) + " and " +
                                std::to_string(system.num_roots));
  }
  if (!system.rhs) throw std::invalid_argument(who + "OdeSystem::rhs is empty");
  if (system.num_roots > 0 && !system.roots)
    throw std::invalid_argument(who + "OdeSystem::roots is empty but num_roots = " +
                                std::to_string(system.num_roots));
  if (x0.size() != static_cast<std::size_t>(system.num_states))
    throw std::invalid_argument(who + "x0 has size " + std::to_string(x0.size()) +
                                ", expected num_states = " + std::to_string(system.num_states));
}

std::span<const SolverInfo> solver_table() { return kSolvers; }

const SolverInfo* find_solver(std::string_view method) {
  for (const SolverInfo& s : kSolvers)
    if (method == s.name) return &s;
  return nullptr;
}

std::vector<std::string> solver_names() {
  std::vector<std::string> names;
  for (const SolverInfo& s : kSolvers) names.emplace_back(s.name);
  return names;
}

std::vector<std::string> restart_policy_names() {
  return {"always", "reuse", "auto"};
}

std::vector<std::string> linear_solver_names() {
  return {"auto", "dense", "klu", "band"};
}

std::unique_ptr<Solver> make_solver(const SolverSettings& settings) {
  const std::string& m = settings.method;
  if (m == "cvode-bdf")
    return std::make_unique<CvodeSolver>(CvodeSolver::Method::kBdf, settings);
  if (m == "cvode-adams") {
    return std::make_unique<CvodeSolver>(CvodeSolver::Method::kAdams, settings);
  }
  if (m == "rk4")
    return std::make_unique<FixedStepSolver>(FixedStepSolver::Method::kRk4, settings);
  if (m == "euler") {
    return std::make_unique<FixedStepSolver>(FixedStepSolver::Method::kEuler, settings);
  }
  std::string known;
  for (const auto& name : solver_names()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown solver method '" + m + "' (known: " + known + ")");
}

}  // namespace solvers
