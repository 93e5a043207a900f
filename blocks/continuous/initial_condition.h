#pragma once
/// Initial conditions taken from an input (Simulink's "initial condition source: external").
///
/// A block that starts a state from an input signal reads that input during the whole first
/// major step (t0), not only at its first call: within that step the input may itself still
/// be settling (e.g. it comes from another block that loads its own initial condition from a
/// port). The block keeps a memory slot of two elements [loaded, t0] (declare it with
/// `declare_mode(name, SizeRule::fixed(2), 0.0)`) and calls one of these from update_major.

#include <Eigen/Core>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace blocks {

/// True while the first major step lasts (and marks it): then the state follows its input.
inline bool in_initial_step(const engine::Eval& ev, engine::MajorStep& m, engine::ModeSlot flag) {
  auto loaded = m.memory(flag);
  if (loaded[0] != 0.0 && ev.t() != loaded[1]) return false;
  loaded[0] = 1.0;
  loaded[1] = ev.t();
  return true;
}

/// Set continuous state `x` to `value` during the first major step; true if it changed.
template <class Value>
bool load_initial_state(const engine::Eval& ev, engine::MajorStep& m, engine::ModeSlot flag,
                        engine::StateSlot x, const Value& value) {
  if (!in_initial_step(ev, m, flag)) return false;
  const auto cur = ev.state(x);
  bool changed = false;
  for (Eigen::Index i = 0; i < cur.size(); ++i) {
    if (cur[i] == value[i]) continue;
    m.reset_state(x, static_cast<int>(i), value[i]);
    changed = true;
  }
  return changed;
}

/// The same for a discrete state.
template <class Value>
bool load_initial_state(const engine::Eval& ev, engine::MajorStep& m, engine::ModeSlot flag,
                        engine::DiscreteSlot x, const Value& value) {
  if (!in_initial_step(ev, m, flag)) return false;
  const auto cur = ev.discrete_state(x);
  bool changed = false;
  for (Eigen::Index i = 0; i < cur.size(); ++i) {
    if (cur[i] == value[i]) continue;
    m.reset_discrete(x, static_cast<int>(i), value[i]);
    changed = true;
  }
  return changed;
}

}  // namespace blocks
