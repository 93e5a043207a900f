// Registry entries (documentation + XML factory) of the continuous blocks.

#include <limits>
#include <memory>

#include "blocks/continuous/derivative.h"
#include "blocks/continuous/integrator.h"
#include "blocks/continuous/state_space.h"
#include "blocks/register_all.h"

namespace blocks {
namespace {

using engine::Attributes;
using Made = std::unique_ptr<engine::Block>;
constexpr double kInf = std::numeric_limits<double>::infinity();

Made make_integrator(const std::string& id, Attributes& p) {
  Integrator::Options o;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(1);
  if (p.has("x0") && p.raw("x0") == "port")
    o.x0_port = true;  // the state starts from input 'x0'
  else
    x0 = p.get<Eigen::VectorXd>("x0", x0);
  o.lower = p.get<double>("lower", -kInf);
  o.upper = p.get<double>("upper", kInf);
  const std::string reset = p.get<std::string>("external_reset", "none");
  if (reset != "none")
    o.reset = parse_edge("external_reset", reset);
  const std::string value = p.get<std::string>("reset_value", "x0");
  if (value != "x0" && value != "port")
    throw engine::ParameterError("reset_value", "expected 'x0' or 'port', got '" + value + "'");
  o.reset_value_port = value == "port";
  return std::make_unique<Integrator>(id, std::move(x0), o);
}

}  // namespace

void register_continuous(engine::Registry& r) {
  r.add({.type = "Integrator",
         .category = "continuous",
         .summary = "Integrator with optional limits and external reset",
         .ports = {{"in", "in", "n (inherited)", "-", "u"},
                   {"reset", "in", "1 or n", "-", "reset trigger r (only with external_reset)"},
                   {"reset_value", "in", "n", "-",
                    "value after a reset (only with reset_value=\"port\")"},
                   {"x0", "in", "n", "-", "initial state, read at t0 (only with x0=\"port\")"},
                   {"out", "out", "n", "-", "y = x"}},
         .params = {{"x0", "vector", "0", "-",
                     "initial state (a scalar is broadcast), or \"port\": from input 'x0' at t0",
                     ""},
                    {"lower", "double", "-inf (none)", "-", "lower limit of the state", ""},
                    {"upper", "double", "+inf (none)", "-", "upper limit of the state", ""},
                    {"external_reset", "string", "none", "-",
                     "none | rising | falling | either: adds input 'reset'", ""},
                    {"reset_value", "string", "x0", "-",
                     "x0 | port: reset to x0, or to input 'reset_value'", ""}},
         .equation = "dx/dt = u (0 while held at a limit), y = x",
         .reference = "",
         .notes = "No feedthrough. Limits: memory 'limit' (0, +1, -1) and zero crossings "
                  "'upper'/'lower'; the state is clamped onto a reached limit and held while u "
                  "points outward. Reset at a major step where 'reset' crossed 0 in the chosen "
                  "direction since the last major step (Simulink trigger rule); zero crossing "
                  "'reset' locates continuous crossings. x0=\"port\": the state is set from "
                  "input 'x0' at the first major step (external initial condition)."},
        make_integrator);

  r.add(
      {.type = "Derivative",
       .category = "continuous",
       .summary = "Numerical derivative du/dt (secant from the last major step)",
       .ports = {},  // generated from the declarations (derivative.cpp)
       .params = {},
       .equation = "y = (u - u_k)/(t - t_k); at t_k: (u_k - u_{k-1})/(t_k - t_{k-1}); 0 at t0",
       .reference = "",
       .notes = "Memory holds the inputs and times of the last two major steps. Depends on "
                "the solver's steps, lags about half a step, amplifies noise and spikes at "
                "discontinuities; prefer an analytic or filtered derivative. Feeds through."},
      [](const std::string& id, Attributes&) -> Made { return std::make_unique<Derivative>(id); });

  r.add({.type = "TransferFcn",
         .category = "continuous",
         .summary = "SISO transfer function num(s)/den(s), proper",
         .ports = {{"in", "in", "1", "-", "u"}, {"out", "out", "1", "-", "y"}},
         .params = {{"num", "vector", "", "-", "numerator, descending powers of s", "[1]"},
                    {"den", "vector", "", "-", "denominator, descending powers of s, den[0] != 0",
                     "[1 2 1]"}},
         .equation = "Y(s)/U(s) = num(s)/den(s); controllable canonical state-space form",
         .reference = "",
         .notes = "States: len(den) - 1, zero initially. Feedthrough only when biproper "
                  "(D = b0 != 0)."},
        [](const std::string& id, Attributes& p) -> Made {
          const Eigen::VectorXd num = p.require<Eigen::VectorXd>("num");
          return std::make_unique<TransferFcn>(id, num, p.require<Eigen::VectorXd>("den"));
        });

  r.add({.type = "StateSpace",
         .category = "continuous",
         .summary = "Linear state-space system",
         .ports = {{"in", "in", "m", "-", "u"}, {"out", "out", "p", "-", "y"}},
         .params = {{"A", "matrix", "", "-", "n x n", "[0 1; -1 -0.5]"},
                    {"B", "matrix", "", "-", "n x m", "[0; 1]"},
                    {"C", "matrix", "", "-", "p x n (a row literal [a b] is a 1 x n row)", "[1 0]"},
                    {"D", "matrix", "", "-", "p x m; 0 means zeros", "0"},
                    {"x0", "vector", "0", "-", "initial state (n, or a scalar broadcast)", ""}},
         .equation = "dx/dt = A x + B u, y = C x + D u",
         .reference = "",
         .notes = "Feedthrough only when D has a non-zero entry."},
        [](const std::string& id, Attributes& p) -> Made {
          Eigen::MatrixXd A = p.require<Eigen::MatrixXd>("A");
          Eigen::MatrixXd B = p.require<Eigen::MatrixXd>("B");
          Eigen::MatrixXd C = p.require<Eigen::MatrixXd>("C");
          Eigen::MatrixXd D = p.require<Eigen::MatrixXd>("D");
          Eigen::VectorXd x0 = p.get<Eigen::VectorXd>("x0", Eigen::VectorXd());
          return std::make_unique<StateSpace>(id, std::move(A), std::move(B), std::move(C),
                                              std::move(D), std::move(x0));
        });
}

}  // namespace blocks
