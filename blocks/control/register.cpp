// Registry entries (documentation + XML factory) of the control blocks: Pid, WrapAngle,
// FirstOrder, BackwardDifference (Fig 7.2 signal chain and Fig 7.5 steering loop; SPEC 4.10,
// 4.13, P-6, ER-30).

#include <limits>
#include <memory>
#include <string>

#include "blocks/control/backward_difference.h"
#include "blocks/control/first_order.h"
#include "blocks/control/pid.h"
#include "blocks/control/wrap_angle.h"
#include "engine/loading/attributes.h"
#include "engine/model/registry.h"

namespace blocks {
namespace {

using engine::Attributes;
using Made = std::unique_ptr<engine::Block>;
constexpr double kInf = std::numeric_limits<double>::infinity();

const engine::ParamDoc kOffset{
    "offset", "double", "0", "s", "first hit, 0 <= offset < period (discrete form only)", ""};

Made make_pid(const std::string& id, Attributes& p) {
  Pid::Params q;
  q.kp = p.get<double>("kp", 0.0);
  q.ki = p.get<double>("ki", 0.0);
  q.kd = p.get<double>("kd", 0.0);
  q.n = p.get<double>("n", 100.0);
  q.lower = p.get<double>("lower", -kInf);
  q.upper = p.get<double>("upper", kInf);
  const std::string aw = p.get<std::string>("anti_windup", "clamping");
  if (aw != "clamping" && aw != "none")
    throw engine::ParameterError("anti_windup", "expected 'clamping' or 'none', got '" + aw + "'");
  q.anti_windup = aw == "none" ? Pid::AntiWindup::kNone : Pid::AntiWindup::kClamping;
  q.period = p.get<double>("period", 0.0);
  q.offset = p.get<double>("offset", 0.0);
  q.x0 = p.get<Eigen::VectorXd>("x0", Eigen::VectorXd::Zero(1));
  return std::make_unique<Pid>(id, std::move(q));
}

}  // namespace

void register_control(engine::Registry& r) {
  r.add({.type = "Pid",
         .category = "control",
         .summary = "Parallel PID with filtered derivative, output limits and clamping "
                    "anti-windup; continuous or discrete (forward Euler)",
         .ports = {{"e", "in", "n (inherited)", "-", "control error e"},
                   {"u", "out", "n", "-", "u = sat(Kp e + I + D, lower, upper)"}},
         .params = {{"kp", "double", "0", "-", "proportional gain Kp", ""},
                    {"ki", "double", "0", "1/s", "integral gain Ki", ""},
                    {"kd", "double", "0", "s", "derivative gain Kd", ""},
                    {"n", "double", "100", "1/s", "derivative filter coefficient N > 0", ""},
                    {"lower", "double", "-inf (none)", "-", "lower output limit", ""},
                    {"upper", "double", "+inf (none)", "-", "upper output limit", ""},
                    {"anti_windup", "string", "clamping", "-",
                     "clamping | none: stop integrating while saturated and the integrand "
                     "drives further out",
                     ""},
                    {"period", "double", "0", "s",
                     "0: continuous; > 0: discrete, forward-Euler integrator and filter "
                     "(N period < 2)",
                     ""},
                    kOffset,
                    {"x0", "vector", "0", "-",
                     "initial integral term I(0) in units of u (a scalar is broadcast)", ""}},
         .equation = "u = sat(Kp e + I + D); I' = Ki e (0 while clamped); D = N (Kd e - F), "
                     "F' = D, i.e. D(s) = Kd N s/(s + N). Discrete: I[k+1] = I[k] + T Ki e[k], "
                     "F[k+1] = F[k] + T D[k]",
         .reference = "Fig 7.5; SPEC 4.13 S-77 (cmd = sat(PID(e))); gains, limits: ER-30",
         .notes = "Element-wise (n from e or a vector x0). States 'integral' (always) and "
                  "'filter' (Kd != 0), continuous or discrete. Continuous limits: memory "
                  "'saturation' with zero crossings 'upper'/'lower' (v - limit) and, with "
                  "clamping and Ki != 0, memory 'clamped' with zero crossing 'integrand'. "
                  "Feedthrough e -> u exactly when Kp != 0 or Kd != 0."},
        make_pid);

  r.add(
      {.type = "WrapAngle",
       .category = "control",
       .summary = "Angle wrapped into (-pi, pi], element-wise",
       .ports = {{"in", "in", "inherited", "rad", "x"}, {"out", "out", "as in", "rad", "wrap(x)"}},
       .params = {},
       .equation = "y = x - 2 pi round(x / 2 pi), with -pi mapped to +pi",
       .reference = "SPEC 0.3 (wrap), Fig 7.5 angle correction (SPEC 4.13, S-77)",
       .notes = "Stateless; out feeds through from in."},
      [](const std::string& id, Attributes&) -> Made { return std::make_unique<WrapAngle>(id); });

  r.add({.type = "FirstOrder",
         .category = "control",
         .summary = "First-order low-pass 1/(tau s + 1), continuous or exactly discretised",
         .ports = {{"in", "in", "inherited (n)", "-", "u"}, {"out", "out", "n", "-", "y"}},
         .params = {{"tau", "double", "", "s", "time constant tau > 0 (P-6: 0.02)", "0.02"},
                    {"y0", "vector", "0", "-",
                     "initial output (a scalar is broadcast), or \"input\": start at the input "
                     "at t0",
                     ""},
                    {"period", "double", "0", "s",
                     "0: continuous; > 0: discrete (exact for a held input)", ""},
                    kOffset},
         .equation = "y' = (u - y)/tau; discrete: y[k+1] = y[k] + (1 - exp(-T/tau)) (u[k] - y[k])",
         .reference = "Fig 7.2 LowPass; SPEC 4.10, P-6 (first order, 20 ms), ER-30",
         .notes = "State 'y' (continuous or discrete). No feedthrough."},
        [](const std::string& id, Attributes& p) -> Made {
          const double tau = p.require<double>("tau");
          Eigen::VectorXd y0 = Eigen::VectorXd::Zero(1);
          const bool from_input = p.has("y0") && p.raw("y0") == "input";
          if (!from_input) y0 = p.get<Eigen::VectorXd>("y0", y0);
          const double period = p.get<double>("period", 0.0);
          return std::make_unique<FirstOrder>(id, tau, std::move(y0), period,
                                              p.get<double>("offset", 0.0), from_input);
        });

  r.add({.type = "BackwardDifference",
         .category = "control",
         .summary = "Sampled rate estimate (u[k] - u[k-1]) / T, first output 0",
         .ports = {},  // generated from the declarations (backward_difference.cpp)
         .params = {{"period", "double", "", "s", "sample period T > 0 (P-6: 0.001)", "0.001"},
                    {"offset", "double", "0", "s", "first hit, 0 <= offset < period", ""}},
         .equation = "y[k] = (u[k] - u[k-1]) / T for k >= 1, y[0] = 0",
         .reference = "Fig 7.2 Derivative; SPEC 4.10, P-6 (backward difference), ER-30",
         .notes = "Discrete states 'u_prev' and 'primed'. Feeds through at the hits."},
        [](const std::string& id, Attributes& p) -> Made {
          const double period = p.require<double>("period");
          return std::make_unique<BackwardDifference>(id, period, p.get<double>("offset", 0.0));
        });
}

}  // namespace blocks
