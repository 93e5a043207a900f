#include "solvers/solver.h"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "solvers/cvode_solver.h"
#include "solvers/rk4_solver.h"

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
