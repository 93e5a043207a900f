#pragma once
/// Local Jacobians: what a block declares about its own derivatives, for linearization
/// (engine/analysis/linearize.h). At an operating point, a block's output y (or its ẋ, or its
/// new discrete state xd⁺) is a function of the block's inputs u_p, its continuous states x and
/// its discrete states xd. A block that can, writes the partial derivatives of one result
/// element i with respect to one input or state element through a JacobianSink; entries it
/// does not write are zero. A block that declares nothing is differentiated numerically by the
/// engine (central differences of that one result around the point), so declaring is an
/// optimisation in accuracy, never a requirement.
///
///   ∂y_i/∂u_p[j]   J.input(i, p, j, v)
///   ∂y_i/∂x[k]     J.state(i, k, v)            k: element of the block's own x (all slots)
///   ∂y_i/∂xd[k]    J.discrete_state(i, k, v)   k: element of the block's own xd (all slots)
///
/// Writing the same (i, variable) twice adds the values.

#include <vector>

#include "engine/model/block.h"

namespace engine {

class JacobianSink {
 public:
  enum class Var : unsigned char { kInput, kState, kDiscreteState };
  struct Entry {
    int row = 0;    ///< element of the result
    Var var = Var::kInput;
    int port = 0;   ///< input port index (kInput)
    int index = 0;  ///< element of that input, or of the block's x / xd
    double value = 0.0;
  };

  void input(int i, InputPort p, int j, double v) { entries_.push_back({i, Var::kInput, p.index, j, v}); }
  void state(int i, int k, double v) { entries_.push_back({i, Var::kState, 0, k, v}); }
  void discrete_state(int i, int k, double v) {
    entries_.push_back({i, Var::kDiscreteState, 0, k, v});
  }

  const std::vector<Entry>& entries() const { return entries_; }
  void clear() { entries_.clear(); }

 private:
  std::vector<Entry> entries_;
};

}  // namespace engine
