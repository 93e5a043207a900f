// Registry entries (documentation + XML factory) of the nonlinear blocks.

#include <memory>

#include "blocks/nonlinear/hit_crossing.h"
#include "blocks/nonlinear/saturation.h"
#include "blocks/nonlinear/switch.h"
#include "blocks/register_all.h"

namespace blocks {
namespace {

using engine::Attributes;
using Made = std::unique_ptr<engine::Block>;

}  // namespace

void register_nonlinear(engine::Registry& r) {
  r.add({.type = "Saturation",
         .category = "nonlinear",
         .summary = "Limit the input to [lower, upper]",
         .ports = {{"in", "in", "inherited", "-", "u"}, {"out", "out", "as in", "-", "y"}},
         .params = {{"lower", "vector", "", "-", "lower limit (scalar or per element)", "-1"},
                    {"upper", "vector", "", "-", "upper limit, >= lower", "1"}},
         .equation = "y = min(max(u, lower), upper)",
         .reference = "",
         .notes = "Memory 'region' (-1, 0, +1) switched at major steps only; zero crossings "
                  "u - lower and u - upper locate the edges. Feeds through."},
        [](const std::string& id, Attributes& p) -> Made {
          Eigen::VectorXd lower = p.require<Eigen::VectorXd>("lower");
          Eigen::VectorXd upper = p.require<Eigen::VectorXd>("upper");
          return std::make_unique<Saturation>(id, std::move(lower), std::move(upper));
        });

  r.add({.type = "HitCrossing",
         .category = "nonlinear",
         .summary = "1 at the instant the input crosses a level",
         .ports = {{"in", "in", "inherited", "-", "u"},
                   {"out", "out", "as in", "-", "1 at the crossing, else 0"}},
         .params = {{"level", "double", "0", "-", "level to detect", ""},
                    {"direction", "string", "either", "-", "rising | falling | either", ""}},
         .equation = "y = 1 at the major step where u - level crossed 0 in direction, else 0",
         .reference = "",
         .notes = "Zero crossing u - level stops the solver there; memory side, hit, t_hit. "
                  "No feedthrough."},
        [](const std::string& id, Attributes& p) -> Made {
          const double level = p.get<double>("level", 0.0);
          const EdgeDirection d =
              parse_edge("direction", p.get<std::string>("direction", "either"));
          return std::make_unique<HitCrossing>(id, level, d);
        });

  r.add({.type = "Switch",
         .category = "nonlinear",
         .summary = "in1 while in2 >= threshold, else in3",
         .ports = {{"in1", "in", "inherited", "-", "u1 (passed when in2 >= threshold)"},
                   {"in2", "in", "1 or as out", "-", "u2, control"},
                   {"in3", "in", "as in1", "-", "u3 (passed otherwise)"},
                   {"out", "out", "common shape", "-", "y"}},
         .params = {{"threshold", "double", "0", "-", "switching threshold on in2", ""}},
         .equation = "y = u1 if u2 >= threshold else u3",
         .reference = "",
         .notes = "Memory 'pass_first' switched at major steps only (zero crossing "
                  "u2 - threshold). Feeds through from in1 and in3; in2 acts through memory."},
        [](const std::string& id, Attributes& p) -> Made {
          return std::make_unique<Switch>(id, p.get<double>("threshold", 0.0));
        });
}

}  // namespace blocks
