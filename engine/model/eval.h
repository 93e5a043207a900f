#pragma once
/// Views handed to a block's functions:
///   Eval         read-only: t, inputs, own outputs, states, discrete states, memory
///   MajorStep    at major steps: write memory, reset continuous states
///   SizeContext  at compile time: read known shapes, set inherited ones
/// and the flat tables behind them (EvalTables, part of a CompiledDiagram; RunState, owned by
/// a Simulation). All signal values live in one contiguous buffer; a view is an Eigen::Map
/// into it, so reading an input or writing an output never allocates.

#include <span>
#include <string>
#include <vector>

#include "engine/model/block.h"
#include "engine/infra/errors.h"

namespace engine {

/// Where one block's data sits in the flat tables and run-time buffers.
struct BlockLayout {
  const Block* block = nullptr;
  std::string id;     ///< qualified id, e.g. "kin.tan_1"
  SourceLoc loc;      ///< where the block was declared
  int input_begin = 0, output_begin = 0;    ///< into EvalTables::input_* / output_*
  int state_slot_begin = 0, discrete_slot_begin = 0, mode_slot_begin = 0, zc_slot_begin = 0;
  int x_begin = 0, x_size = 0;              ///< continuous states in x
  int xd_begin = 0, xd_size = 0;            ///< discrete states in xd
  int mem_begin = 0, mem_size = 0;          ///< memory ("modes") in mem
  int g_begin = 0, g_size = 0;              ///< zero-crossing functions in g
  int cache_begin = 0;                      ///< first of the block's cache cells
  int rate = -1;  ///< -1 continuous/inherited, -2 constant, >= 0 index of a discrete rate
};

/// Immutable lookup tables built by compile().
struct EvalTables {
  std::vector<BlockLayout> blocks;
  std::vector<int> input_offset;   ///< per (block, input): offset of the driving output's value
  std::vector<Shape> input_shape;
  std::vector<int> output_offset;  ///< per (block, output): offset of its value in `signals`
  std::vector<Shape> output_shape;
  std::vector<int> slot_offset;    ///< per state/discrete/mode/zc slot: offset in its buffer
  std::vector<int> slot_size;
  int num_signals = 0, num_x = 0, num_xd = 0, num_mem = 0, num_g = 0;
  int num_caches = 0;  ///< cache cells of all blocks (Block::caches())
};

/// Mutable run-time values, owned by a Workspace (or a test harness).
struct RunState {
  double t = 0.0;
  const double* x = nullptr;   ///< continuous state (the solver's vector during a step)
  double* signals = nullptr;   ///< every output value
  double* xd = nullptr;        ///< discrete states
  double* mem = nullptr;       ///< major-step memory
  const int* g_fired = nullptr;///< per zero-crossing: +1 rising, -1 falling, 0 (major steps only)
  const bool* rate_hit = nullptr;  ///< per discrete rate: hit now (major steps only)
  bool major = false;          ///< true while handling a major step
  BlockScratch* const* scratch = nullptr;  ///< per block (null: none), see Block::make_scratch
  CacheCell* const* caches = nullptr;      ///< per cache cell, see Block::declare_cache
  /// Evaluation pass: bumped whenever t, x or an input may have changed; caches computed in
  /// an earlier pass are stale. 0 means "no passes counted": every read recomputes.
  std::uint64_t pass = 0;
};

class Eval {
 public:
  Eval(const EvalTables& tab, const RunState& rs, int block)
      : tab_(&tab), rs_(&rs), lay_(&tab.blocks[block]), block_(block) {}

  double t() const { return rs_->t; }
  const std::string& block_id() const { return lay_->id; }

  ConstVectorRef input(InputPort p) const {
    const int k = lay_->input_begin + p.index;
    return {rs_->signals + tab_->input_offset[k], tab_->input_shape[k].size()};
  }
  ConstMatrixRef input_matrix(InputPort p) const {
    const int k = lay_->input_begin + p.index;
    const Shape& s = tab_->input_shape[k];
    return {rs_->signals + tab_->input_offset[k], s.rows, s.cols};
  }
  Shape input_shape(InputPort p) const { return tab_->input_shape[lay_->input_begin + p.index]; }
  int input_size(InputPort p) const { return input_shape(p).size(); }

  /// Current (last computed or held) value of one of this block's outputs.
  ConstVectorRef output(OutputPort p) const {
    const int k = lay_->output_begin + p.index;
    return {rs_->signals + tab_->output_offset[k], tab_->output_shape[k].size()};
  }
  Shape output_shape(OutputPort p) const {
    return tab_->output_shape[lay_->output_begin + p.index];
  }

  ConstVectorRef state(StateSlot s) const {
    const int k = lay_->state_slot_begin + s.index;
    return {rs_->x + tab_->slot_offset[k], tab_->slot_size[k]};
  }
  /// All continuous states of the block, concatenated.
  ConstVectorRef states() const { return {rs_->x + lay_->x_begin, lay_->x_size}; }
  ConstVectorRef discrete_state(DiscreteSlot s) const {
    const int k = lay_->discrete_slot_begin + s.index;
    return {rs_->xd + tab_->slot_offset[k], tab_->slot_size[k]};
  }
  ConstVectorRef memory(ModeSlot s) const {
    const int k = lay_->mode_slot_begin + s.index;
    return {rs_->mem + tab_->slot_offset[k], tab_->slot_size[k]};
  }
  int zero_crossing_size(ZeroCrossingSlot z) const {
    return tab_->slot_size[lay_->zc_slot_begin + z.index];
  }
  /// At a major step: direction (+1 rising, -1 falling) in which element j of zero-crossing
  /// slot z changed sign in the step just taken, 0 if it did not.
  int zero_crossing_fired(ZeroCrossingSlot z, int j = 0) const {
    if (!rs_->g_fired) return 0;
    const int k = lay_->zc_slot_begin + z.index;
    return rs_->g_fired[tab_->slot_offset[k] + j];
  }
  /// True while the engine handles a major step (memory may change only then).
  bool major_step() const { return rs_->major; }
  /// True at a sample hit of this block's own discrete rate.
  bool sample_hit() const {
    return lay_->rate >= 0 && rs_->rate_hit != nullptr && rs_->rate_hit[lay_->rate];
  }

  /// The value of one of this block's caches in this evaluation pass (computed on first read).
  template <class T>
  const T& cache(CacheSlot<T> c) const {
    CacheCell& cell = *rs_->caches[lay_->cache_begin + c.index];
    if (cell.pass != rs_->pass || rs_->pass == 0) {
      lay_->block->caches()[c.index].calc(*lay_->block, *this, cell);
      cell.pass = rs_->pass;
      ++cell.fills;
    }
    return static_cast<const CacheValue<T>&>(cell).value;
  }
  /// This block's scratch in the current workspace (created by Block::make_scratch()).
  template <class S>
  S& scratch() const {
    BlockScratch* s = rs_->scratch[block_];
    ENGINE_DEMAND(s != nullptr);
    return static_cast<S&>(*s);
  }
  /// The buffers of this block for run_kernel() writing output y (see Block::kernel()).
  KernelArgs kernel_args(VectorRef y) const {
    KernelArgs a;
    a.signals = rs_->signals;
    a.in_offset = tab_->input_offset.data() + lay_->input_begin;
    a.in_shape = tab_->input_shape.data() + lay_->input_begin;
    a.nin = static_cast<int>(lay_->block->inputs().size());
    a.x = rs_->x + lay_->x_begin;
    a.xd = rs_->xd + lay_->xd_begin;
    a.mem = rs_->mem + lay_->mem_begin;
    a.y = y.data();
    a.ny = static_cast<int>(y.size());
    a.t = rs_->t;
    return a;
  }
  /// This block's scratch, or null when it made none.
  BlockScratch* scratch_or_null() const { return rs_->scratch ? rs_->scratch[block_] : nullptr; }

 private:
  const EvalTables* tab_;
  const RunState* rs_;
  const BlockLayout* lay_;
  int block_;
};

/// Write access at a major step: memory, continuous-state resets, discrete-state resets.
class MajorStep {
 public:
  MajorStep(const EvalTables& tab, RunState& rs, double* x, int block)
      : tab_(&tab), rs_(&rs), x_(x), lay_(&tab.blocks[block]) {}

  VectorRef memory(ModeSlot s) {
    const int k = lay_->mode_slot_begin + s.index;
    return {rs_->mem + tab_->slot_offset[k], tab_->slot_size[k]};
  }
  /// Reset (part of) a continuous state; the solver is re-initialised afterwards.
  void reset_state(StateSlot s, int element, double value) {
    const int k = lay_->state_slot_begin + s.index;
    ENGINE_DEMAND(element >= 0 && element < tab_->slot_size[k]);
    x_[tab_->slot_offset[k] + element] = value;
    state_reset_ = true;
  }
  bool state_reset() const { return state_reset_; }
  /// Set (part of) a discrete state, e.g. to initialise it from an input at t0.
  void reset_discrete(DiscreteSlot s, int element, double value) {
    const int k = lay_->discrete_slot_begin + s.index;
    ENGINE_DEMAND(element >= 0 && element < tab_->slot_size[k]);
    rs_->xd[tab_->slot_offset[k] + element] = value;
  }

 private:
  const EvalTables* tab_;
  RunState* rs_;
  double* x_;
  const BlockLayout* lay_;
  bool state_reset_ = false;
};

/// Compile-time shape inference for one block.
class SizeContext {
 public:
  SizeContext(const Block& block, std::span<Shape> in, std::span<Shape> out, bool final_pass)
      : block_(block), in_(in), out_(out), final_(final_pass) {}
  int num_inputs() const { return static_cast<int>(in_.size()); }
  int num_outputs() const { return static_cast<int>(out_.size()); }
  Shape input(InputPort p) const { return in_[p.index]; }
  Shape output(OutputPort p) const { return out_[p.index]; }
  /// Set an output's shape (it must be inherited or equal). Conflicts are reported.
  void set_output(OutputPort p, Shape s);
  /// Constrain an inherited input (checked against its connection).
  void set_input(InputPort p, Shape s);
  /// Last pass: blocks may fall back to defaults for shapes still unknown.
  bool final_pass() const { return final_; }
  /// Record a size problem of this block (e.g. "inputs of Sum differ: 3 and 2").
  void fail(std::string message) { errors_.push_back(std::move(message)); }
  bool changed() const { return changed_; }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  const Block& block_;
  std::span<Shape> in_;  ///< the block's input shapes (the caller's storage)
  std::span<Shape> out_;
  bool final_;
  bool changed_ = false;
  std::vector<std::string> errors_;
};

}  // namespace engine
