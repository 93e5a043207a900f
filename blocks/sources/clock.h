#pragma once
/// Clock: the simulation time.
///
///   y = t
///
/// Stateless, no inputs, continuous sample time.

#include <string>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

class Clock final : public engine::Block {
 public:
  /// No inputs and no states: the output is a function of time alone (nothing to write).
  bool output_jacobian(engine::OutputPort o, const engine::Eval& ev,
                       engine::JacobianSink& J) const override;
  explicit Clock(std::string id) : Block(std::move(id), "Clock") {
    declare_output("out", engine::Shape::scalar(), &Clock::calc_y, engine::kNoFeedthrough, "s", "t");
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y[0] = ev.t(); }  // y = t
};

}  // namespace blocks
