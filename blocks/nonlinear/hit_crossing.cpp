#include "blocks/nonlinear/hit_crossing.h"

#include "blocks/math/checks.h"
#include "engine/loading/attributes.h"
#include "engine/model/eval.h"
#include "engine/model/registry.h"

namespace blocks {

const engine::BlockRegistration kHitCrossingRegistration{
    {.type = "HitCrossing",
     .category = "nonlinear",
     .summary = "1 at the instant the input crosses a level",
     .ports = {},
     .params = {{"level", "double", "0", "-", "level to detect", "", "finite"},
                {"direction", "string", "either", "-", "rising | falling | either", ""}},
     .equation = "y = 1 at the major step where u - level crossed 0 in direction, else 0",
     .reference = "",
     .notes = "Zero crossing u - level stops the solver there; memory side, hit, t_hit. "
              "No feedthrough."},
    [](const std::string& id, engine::Attributes& p) -> std::unique_ptr<engine::Block> {
      const double level = p.get<double>("level");
      const EdgeDirection d = parse_edge("direction", p.get<std::string>("direction"));
      return std::make_unique<HitCrossing>(id, level, d);
    }};

HitCrossing::HitCrossing(std::string id, double level, EdgeDirection direction)
    : Block(std::move(id), "HitCrossing"),
      level_(checks::finite("level", level)),
      direction_(direction) {
  in_ = declare_input("in", engine::Shape::inherited(), "", "u");
  declare_output("out", engine::Shape::inherited(), &HitCrossing::calc_y, engine::kNoFeedthrough,
                 "", "1 at the crossing, else 0", "as in");
  side_ = declare_mode("side", engine::SizeRule::like(in_), kSideUnknown);
  hit_ = declare_mode("hit", engine::SizeRule::like(in_), 0.0);
  t_hit_ = declare_mode("t_hit", engine::SizeRule::like(in_), 0.0);
  crossing_ = declare_zero_crossing("u - level", engine::SizeRule::like(in_));
}

void HitCrossing::calc_y(const engine::Eval& ev, engine::VectorRef y) const {
  const auto hit = ev.memory(hit_);
  const auto t_hit = ev.memory(t_hit_);
  for (Eigen::Index i = 0; i < y.size(); ++i)
    y[i] = (hit[i] != 0.0 && ev.t() == t_hit[i]) ? 1.0 : 0.0;
}

void HitCrossing::calc_zero_crossings(const engine::Eval& ev, engine::VectorRef g) const {
  g = ev.input(in_).array() - level_;
}

bool HitCrossing::update_major(const engine::Eval& ev, engine::MajorStep& m) const {
  const auto u = ev.input(in_);
  auto side = m.memory(side_);
  auto hit = m.memory(hit_);
  auto t_hit = m.memory(t_hit_);
  bool changed = false;
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const int now =
        side_of_zero(u[i] - level_, ev.zero_crossing_fired(crossing_, static_cast<int>(i)));
    const int edge = edge_between(side[i], now);
    side[i] = now;  // bookkeeping: y does not depend on it
    if (edge_matches(direction_, edge)) {
      hit[i] = 1.0;
      t_hit[i] = ev.t();
      changed = true;  // y goes 0 -> 1 at this instant
    } else if (hit[i] != 0.0 && ev.t() != t_hit[i]) {
      hit[i] = 0.0;  // an older hit: y is already 0 here, nothing to re-evaluate
    }
  }
  return changed;
}

bool HitCrossing::output_jacobian(engine::OutputPort, const engine::Eval&,
                                  engine::JacobianSink&) const {
  return true;
}

}  // namespace blocks
