#include "blocks/register_all.h"

namespace blocks {

void register_all(engine::Registry& r) {
  // Every block type declared beside its block (engine::BlockRegistration).
  for (const engine::BlockType& t : engine::builtin_block_types()) r.add(t);
}

}  // namespace blocks
