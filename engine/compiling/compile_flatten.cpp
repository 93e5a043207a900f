// Flattening: the Diagram tree as one list of blocks with qualified ids, and the per-port
// tables the later passes fill.

#include "engine/compiling/compile_passes.h"

namespace engine::compile_detail {

// In: the Diagram and its subsystems. Out: one flat block per block instance (qualified ids
// "sub.blk"; a scope's blocks consecutive), the scope tree, the per-port tables sized with
// every input undriven. Linear in blocks + subsystems (a scope's children are a std::map: a
// logarithm of its subsystem count per subsystem).
void Compiler::flatten() {
  root_ = std::make_unique<Scope>();
  root_->diagram = diagram_.get();
  flatten_scope(*root_);
  const std::size_t nb = flat_.size();
  in_base_.assign(nb + 1, 0);
  out_base_.assign(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    in_base_[b + 1] = in_base_[b] + static_cast<int>(flat_[b].block->inputs().size());
    out_base_[b + 1] = out_base_[b] + static_cast<int>(flat_[b].block->outputs().size());
  }
  driver_.assign(static_cast<std::size_t>(in_base_[nb]), -1);
}

void Compiler::flatten_scope(Scope& scope) {
  scope.first_block = static_cast<int>(flat_.size());
  for (const auto& entry : scope.diagram->blocks()) {
    flat_.push_back({entry.block.get(), scope.qualified(entry.block->id()), &entry.loc});
  }
  for (const auto& sub : scope.diagram->subsystems()) {
    auto child = std::make_unique<Scope>();
    child->diagram = sub.diagram.get();
    child->prefix = scope.qualified(sub.id) + ".";
    child->parent = &scope;
    child->id = sub.id;
    child->loc = sub.loc;
    Scope& ref = *child;
    scope.child_at.push_back(&ref);
    scope.children[sub.id] = std::move(child);
    flatten_scope(ref);
  }
}

}  // namespace engine::compile_detail
