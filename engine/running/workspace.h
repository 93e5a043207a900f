#pragma once
/// Workspace: everything one simulation writes, separate from the model it runs.
///
/// A CompiledDiagram is the model (Drake's System): blocks, layout, execution order and
/// initial values, immutable after compile() and shared by any number of simulations on any
/// number of threads. A Workspace (Drake's Context) is one simulation's copy of every value a
/// run mutates: signals, continuous and discrete states, memory, zero-crossing flags, sample
/// hits, each block's scratch (Block::make_scratch) and cache cells (Block::declare_cache).
/// Create one with `model.make_workspace()`; it refers to the model, which must outlive it.
///
/// Parameter-independent: the model's layout (offsets, sizes, order). Parameter-dependent:
/// the block objects, x0/xd0/mem0, and the scratch each block makes from its parameters, so
/// a parameter change rebuilds the affected blocks' scratch (BlockStorage::rebuild_block).

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/model/block.h"
#include "engine/model/eval.h"

namespace engine {

class CompiledDiagram;

/// Scratch and cache cells of the blocks of one EvalTables (part of a Workspace; the block
/// test harness uses it alone).
class BlockStorage {
 public:
  BlockStorage() = default;
  explicit BlockStorage(const EvalTables& tab) { build(tab); }
  /// (Re)create every block's scratch and cache cells.
  void build(const EvalTables& tab);
  /// (Re)create block b's scratch and cache cells (e.g. after a parameter change).
  void rebuild_block(const EvalTables& tab, int b);
  /// Point rs at the scratch and cache tables.
  void bind(RunState& rs) const;
  /// Total number of cache computations so far (tests: "computed once per evaluation").
  long cache_fills() const;

 private:
  std::vector<std::unique_ptr<BlockScratch>> scratch_;
  std::vector<BlockScratch*> scratch_ptr_;
  std::vector<std::unique_ptr<CacheCell>> caches_;
  std::vector<CacheCell*> cache_ptr_;
};

class Workspace {
 public:
  explicit Workspace(const CompiledDiagram& model);
  Workspace(const Workspace&) = delete;
  Workspace& operator=(const Workspace&) = delete;

  const CompiledDiagram& model() const { return *model_; }
  /// Back to the model's initial values (states, memory; signals zero; caches stale).
  void reset();
  long cache_fills() const { return storage_.cache_fills(); }
  BlockStorage& storage() { return storage_; }

  std::vector<double> signals, x, xd, mem;
  std::vector<int> g_fired;
  std::unique_ptr<bool[]> rate_hit;
  RunState rs;  ///< views of the buffers above (rs.x may point elsewhere during a step)

 private:
  const CompiledDiagram* model_;
  BlockStorage storage_;
};

}  // namespace engine
