#pragma once
/// Internal layout helpers shared by compile() and test harnesses: sizing a block's state,
/// memory and zero-crossing slots once its port shapes are known.

#include <string>
#include <vector>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace engine::detail {

/// Initial values collected while laying blocks out.
struct InitialValues {
  std::vector<double> x, xd, mem;
  std::vector<std::string> state_names;  ///< per element of x
};

/// Append the state, discrete-state, memory and zero-crossing slots of `block` (ports already
/// shaped as `in`/`out`) to `t`, filling the slot fields of `L`. Problems (e.g. an x0 of the
/// wrong length) are appended to `errors`.
void place_slots(EvalTables& t, BlockLayout& L, const Block& block, std::span<const Shape> in,
                 std::span<const Shape> out, const std::string& qualified_id, InitialValues& init,
                 std::vector<std::string>& errors);

}  // namespace engine::detail
