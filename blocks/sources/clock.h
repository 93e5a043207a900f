#pragma once
/// Clock: the simulation time.
///
///   y = t
///
///   port  dir  size  unit  symbol
///   out   out  1     s     t
///
/// Stateless, no inputs, continuous sample time.

#include <string>

#include "engine/block.h"
#include "engine/eval.h"

namespace blocks {

class Clock final : public engine::Block {
 public:
  explicit Clock(std::string id) : Block(std::move(id), "Clock") {
    declare_output("out", engine::Shape::scalar(), &Clock::calc_y, engine::kNoFeedthrough, "s");
  }

 private:
  void calc_y(const engine::Eval& ev, engine::VectorRef y) const { y[0] = ev.t(); }  // y = t
};

}  // namespace blocks
